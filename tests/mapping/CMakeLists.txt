# Map building and the map folder format (issue 5). Suites and tests are named mapping_* for ctest -R mapping;
# no test measures time.
#
# Without data: the format, the writer's versions and refusals, and the builder's parts on synthetic input.
rivermap_gtest(test_mapping
  SOURCES map_format_test.cpp map_writer_test.cpp mapping_parts_test.cpp survey_water_level_test.cpp
  DEPS rivermap::map rivermap::mapping)

# On the tiny river. The survey pass and its adjusted trajectory are those of tests/odometry's regression
# fixtures (not generated twice); the navigation pass (water 0.3 m higher, moored boats moved or gone) is
# generated here, cut to its first 95 s (~20 s, 1.2 GB): enough to pass the boat near x = 190 that has left.
set(_odometry_tiny "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny")
set(_tiny "${CMAKE_CURRENT_BINARY_DIR}/navigation_tiny")  # not "tiny": rivermap-sim would read it as a scenario file
set(_maps "${CMAKE_CURRENT_BINARY_DIR}/maps")
add_test(NAME mapping_tiny_navigation_data
  COMMAND rivermap-sim --scenario tiny --pass navigation --duration 95 -o "${_tiny}")
set_tests_properties(mapping_tiny_navigation_data PROPERTIES FIXTURES_SETUP mapping_navigation)

# The maps the gtests read: from the true trajectory, from the adjusted one, and from both passes.
add_test(NAME mapping_build_tiny_gt
  COMMAND rivermap-map build -q --pass "${_odometry_tiny}/survey:ground-truth" -o "${_maps}/tiny_gt")
set_tests_properties(mapping_build_tiny_gt PROPERTIES FIXTURES_SETUP mapping_maps FIXTURES_REQUIRED odometry_regression
  PASS_REGULAR_EXPRESSION "map .*tiny_gt: version [0-9]+")
add_test(NAME mapping_build_tiny_adjusted
  COMMAND rivermap-map build -q --pass "${_odometry_tiny}/survey:${_odometry_tiny}/adjusted.tum" -o "${_maps}/tiny_adjusted")
set_tests_properties(mapping_build_tiny_adjusted PROPERTIES FIXTURES_SETUP mapping_maps
  FIXTURES_REQUIRED odometry_regression_run PASS_REGULAR_EXPRESSION "map .*tiny_adjusted: version [0-9]+")
add_test(NAME mapping_build_tiny_two_pass
  COMMAND rivermap-map build -q --trajectory ground-truth --pass "${_odometry_tiny}/survey" --pass "${_tiny}/navigation"
          -o "${_maps}/tiny_two_pass")
set_tests_properties(mapping_build_tiny_two_pass PROPERTIES FIXTURES_SETUP mapping_maps
  FIXTURES_REQUIRED "odometry_regression;mapping_navigation" PASS_REGULAR_EXPRESSION "map .*tiny_two_pass: version [0-9]+")

# rivermap_gtest with the fixtures above required by every discovered test.
add_executable(test_mapping_tiny tiny_map_test.cpp)
rivermap_target_defaults(test_mapping_tiny)
target_link_libraries(test_mapping_tiny PRIVATE rivermap::mapping rivermap::map rivermap::octomap GTest::gtest_main)
target_compile_definitions(test_mapping_tiny PRIVATE
  RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  RIVERMAP_MAPPING_TINY_SURVEY="${_odometry_tiny}/survey"
  RIVERMAP_MAPPING_TINY_ADJUSTED="${_odometry_tiny}/adjusted.tum"
  RIVERMAP_MAPPING_TINY_NAVIGATION="${_tiny}/navigation"
  RIVERMAP_MAPPING_MAPS="${_maps}")
add_dependencies(test_mapping_tiny rivermap-map)
gtest_discover_tests(test_mapping_tiny DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED "mapping_maps;odometry_regression_run")

# The CLI: help, and what it refuses before any long work.
add_test(NAME mapping_cli_help COMMAND rivermap-map --help)
set_tests_properties(mapping_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "build.*accuracy.*info")
add_test(NAME mapping_cli_build_help COMMAND rivermap-map build --help)
set_tests_properties(mapping_cli_build_help PROPERTIES
  PASS_REGULAR_EXPRESSION "--pass.*--tile-size FLOAT=50.*--band TEXT=1.5:6.0.*--octree-step INT=4.*What the build does")
add_test(NAME mapping_cli_missing_pass
  COMMAND rivermap-map build --pass "${CMAKE_CURRENT_BINARY_DIR}/no_such_pass:ground-truth" -o "${_maps}/never")
set_tests_properties(mapping_cli_missing_pass PROPERTIES PASS_REGULAR_EXPRESSION "no_such_pass: no such pass folder")
add_test(NAME mapping_cli_bad_band
  COMMAND rivermap-map build --pass "${_odometry_tiny}/survey:ground-truth" --band 1.5-2.5 -o "${_maps}/never")
set_tests_properties(mapping_cli_bad_band PROPERTIES PASS_REGULAR_EXPRESSION "--band '1.5-2.5': expected MIN:MAX")
add_test(NAME mapping_cli_no_trajectory COMMAND rivermap-map build --pass "${_odometry_tiny}/survey" -o "${_maps}/never")
set_tests_properties(mapping_cli_no_trajectory PROPERTIES FIXTURES_REQUIRED odometry_regression
  PASS_REGULAR_EXPRESSION "no trajectory; give DIR:TRAJ.tum")
add_test(NAME mapping_cli_wrong_trajectory
  COMMAND rivermap-map build --pass "${_odometry_tiny}/survey:${_tiny}/navigation/ground_truth/T_map_vlp32c.tum" -o "${_maps}/never")
set_tests_properties(mapping_cli_wrong_trajectory PROPERTIES FIXTURES_REQUIRED "odometry_regression;mapping_navigation"
  PASS_REGULAR_EXPRESSION "covers 0 of the 1602 sweeps of pass 'survey'")
# A map folder in another frame (JPRCS zone 9; the tiny passes are local ENU): refused before the build.
configure_file(data/other_projection/map.json "${CMAKE_CURRENT_BINARY_DIR}/other_projection/map.json" COPYONLY)
add_test(NAME mapping_cli_other_projection
  COMMAND rivermap-map build --pass "${_odometry_tiny}/survey:ground-truth" -o "${CMAKE_CURRENT_BINARY_DIR}/other_projection")
set_tests_properties(mapping_cli_other_projection PROPERTIES FIXTURES_REQUIRED odometry_regression
  PASS_REGULAR_EXPRESSION "map.json: the map is in another frame \\(jprcs zone 9.*refusing to rebuild")
add_test(NAME mapping_cli_info COMMAND rivermap-map info "${_maps}/tiny_gt" --verify)
set_tests_properties(mapping_cli_info PROPERTIES FIXTURES_REQUIRED mapping_maps
  PASS_REGULAR_EXPRESSION "trajectory ground-truth.*all [0-9]+ tiles match their SHA-256"
  FAIL_REGULAR_EXPRESSION "builds the others on first use")  # build stores every tile's search structures
add_test(NAME mapping_cli_accuracy COMMAND rivermap-map accuracy "${_maps}/tiny_gt" --tiles 3)
set_tests_properties(mapping_cli_accuracy PROPERTIES FIXTURES_REQUIRED mapping_maps
  PASS_REGULAR_EXPRESSION "all +[0-9]+ +0\\.0[0-9]+ +0\\.00[0-4]")
