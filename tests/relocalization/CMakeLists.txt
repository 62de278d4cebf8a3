# Relocalization tests. Suites are named relocalization_* for ctest -R relocalization; no test measures time.
#
# Without data: tile sets against brute force, the coarse search against an exhaustive one, and the
# relocalizer on a synthetic river whose truth is known by construction.
rivermap_gtest(test_relocalization
  SOURCES tile_set_test.cpp coarse_test.cpp relocalizer_test.cpp
  DEPS rivermap::relocalization)

# On the tiny river: navigation scans against the map rivermap-map builds from the tiny survey with its true
# trajectory. The pass and the map are tests/mapping's fixtures (not generated twice).
add_executable(test_relocalization_tiny tiny_test.cpp)
rivermap_target_defaults(test_relocalization_tiny)
target_link_libraries(test_relocalization_tiny PRIVATE rivermap::relocalization rivermap::odometry rivermap::dataset GTest::gtest_main)
target_compile_definitions(test_relocalization_tiny PRIVATE
  RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  RIVERMAP_RELOCALIZATION_TINY_MAP="${PROJECT_BINARY_DIR}/tests/mapping/maps/tiny_gt"
  RIVERMAP_RELOCALIZATION_TINY_NAVIGATION="${PROJECT_BINARY_DIR}/tests/mapping/navigation_tiny/navigation")
add_dependencies(test_relocalization_tiny rivermap-relocalize)
gtest_discover_tests(test_relocalization_tiny DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED "mapping_maps;mapping_navigation")

add_test(NAME relocalization_cli_help COMMAND rivermap-relocalize --help)
set_tests_properties(relocalization_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "Exit 0 ok.*--prior.*--sigma")
add_test(NAME relocalization_cli_missing_map
  COMMAND rivermap-relocalize "${CMAKE_CURRENT_BINARY_DIR}/no_such_map" "${CMAKE_CURRENT_BINARY_DIR}/no.pcd" --prior 0 0 0 0 0 0)
set_tests_properties(relocalization_cli_missing_map PROPERTIES PASS_REGULAR_EXPRESSION "no.pcd")

# bench_relocalization keeps building and working: a few tiny scans, PCL included (~5 s).
add_test(NAME relocalization_bench_smoke
  COMMAND bench_relocalization --navigation "${PROJECT_BINARY_DIR}/tests/mapping/navigation_tiny/navigation"
          --map "${PROJECT_BINARY_DIR}/tests/mapping/maps/tiny_gt" --every 100 --kidnapped 3 --outside 3)
set_tests_properties(relocalization_bench_smoke PROPERTIES FIXTURES_REQUIRED "mapping_maps;mapping_navigation"
  PASS_REGULAR_EXPRESSION "PCL NDT.*PCL ICP.*rivermap \\(outside\\) +B +3 .*no_map 3")
