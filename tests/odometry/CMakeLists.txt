# Odometry tests: preprocessing, degeneracy, LMedS ICP on synthetic scenes built in the tests (truth known by
# construction), and the pipeline on a 15 s tiny survey generated once per run. Suites are named odometry_*
# for ctest -R odometry; no test measures time.
rivermap_gtest(test_odometry
  SOURCES preprocess_test.cpp degeneracy_test.cpp icp_test.cpp pipeline_test.cpp
  DEPS rivermap::odometry rivermap::sim rivermap::dataset)

# The odometry CLI end to end on a real capture imported by rivermap-import (no GNSS in it: conventional
# mode in the frame of the first sweep). The import test of tests/sensors makes the pass folder.
set(_imported "${PROJECT_BINARY_DIR}/tests/odometry/imported_b")
set(_velodyne "${RIVERMAP_REAL_DATA_DIR}/velodyne")
add_test(NAME odometry_cli_import_real_capture
  COMMAND $<TARGET_FILE:rivermap-import> -q
          --lidar "vlp16=VLP-16:${_velodyne}/vlp16_b.pcap:${_velodyne}/params/VLP16db.yaml" -o "${_imported}")
set_tests_properties(odometry_cli_import_real_capture PROPERTIES FIXTURES_SETUP odometry_imported)
add_test(NAME odometry_cli_on_real_capture
  COMMAND $<TARGET_FILE:rivermap-odometry> "${_imported}" --lidar vlp16 --mode conventional
          -o "${PROJECT_BINARY_DIR}/tests/odometry/imported_b.tum")
set_tests_properties(odometry_cli_on_real_capture PROPERTIES FIXTURES_REQUIRED odometry_imported
  PASS_REGULAR_EXPRESSION "2 frames, [0-9.]+ ms per frame")
add_test(NAME odometry_cli_gnss_slam_needs_fix
  COMMAND $<TARGET_FILE:rivermap-odometry> "${_imported}" --lidar vlp16 -o "${PROJECT_BINARY_DIR}/tests/odometry/x.tum")
set_tests_properties(odometry_cli_gnss_slam_needs_fix PROPERTIES FIXTURES_REQUIRED odometry_imported
  PASS_REGULAR_EXPRESSION "no RTK FIX baseline.*--mode conventional")
add_test(NAME odometry_cli_help COMMAND $<TARGET_FILE:rivermap-odometry> --help)
set_tests_properties(odometry_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "gnss-slam.*conventional.*--paper.*--adjusted")
