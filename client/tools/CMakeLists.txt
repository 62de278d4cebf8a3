# Client programs: one folder each, a thin main.cpp over the client libraries.
add_subdirectory(rivermap-odometry)
add_subdirectory(rivermap-import)
add_subdirectory(rivermap-register)
add_subdirectory(rivermap-client)
add_subdirectory(rivermap-replay)
