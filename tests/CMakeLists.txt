include(GoogleTest)

# Real recordings shipped beside the repository (gpsd logs, Velodyne captures); CI copies shared/ there too.
set(RIVERMAP_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH "real sensor recordings")

# One gtest executable per module; every test case is registered with CTest.
function(rivermap_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  rivermap_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    RIVERMAP_REAL_DATA_DIR="${RIVERMAP_REAL_DATA_DIR}"
    RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(io)
add_subdirectory(geo)
add_subdirectory(nmea)
add_subdirectory(dataset)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(velodyne)
add_subdirectory(sensors)
add_subdirectory(recording)
add_subdirectory(replay)
add_subdirectory(onboard)
add_subdirectory(positioning)
add_subdirectory(registration)
add_subdirectory(odometry)
add_subdirectory(pipeline)
add_subdirectory(mapping)
add_subdirectory(map_store)
add_subdirectory(map_update)
add_subdirectory(relocalization)
add_subdirectory(service)
add_subdirectory(security)
add_subdirectory(console)
add_subdirectory(bench)
add_subdirectory(deploy)
