# The project's common library: one folder, one static library, one namespace (rivermap::<folder>).
# Dependency order: core <- io <- geo <- nmea <- velodyne <- dataset <- sim, eval; registration stands alone (Eigen); dds
# over idl; systemd (sd_notify) stands alone; tools/ holds the CLIs over them.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(geo)
add_subdirectory(nmea)
add_subdirectory(velodyne)
add_subdirectory(dataset)
add_subdirectory(registration)
add_subdirectory(dds)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(map)
add_subdirectory(systemd)
add_subdirectory(tools)
