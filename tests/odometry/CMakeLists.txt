# Odometry tests: preprocessing on synthetic scenes built in the tests (truth known by
# construction), and the pipeline on a 15 s tiny survey generated once per run. Suites are named odometry_*
# for ctest -R odometry; no test measures time.
rivermap_gtest(test_odometry
  SOURCES preprocess_test.cpp pipeline_test.cpp start_test.cpp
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

# Regression gates on the tiny survey: the whole GNSS/SLAM chain (simulator -> odometry -> least squares and
# the paper's offline method -> evaluation). Measured 2026-12-20 (the boat's wander no longer stepping
# sideways): adjusted 0.026 m overall, 0.017 m short cover, 0.022 m long cover, 0.025 m vertical; the paper's
# method 0.027 / 0.021 / 0.018 / 0.051 m (2026-12-17, sampling seeds 1-4: within 2 mm of these). The bounds
# sit about 25 % above, so a regression of a few millimetres fails. docs/odometry.md has the targets.
set(_tiny "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny")
# Both passes: the service tests (tests/service) build a map from this survey and sail the navigation pass.
add_test(NAME odometry_regression_tiny_data
  COMMAND rivermap-sim --scenario tiny -o "${_tiny}")
set_tests_properties(odometry_regression_tiny_data PROPERTIES FIXTURES_SETUP odometry_regression)
add_test(NAME odometry_regression_tiny_run
  COMMAND rivermap-odometry "${_tiny}/survey" -o "${_tiny}/gnss_slam.tum" --paper "${_tiny}/paper.tum"
          --adjusted "${_tiny}/adjusted.tum" --odom "${_tiny}/odom.tum")
set_tests_properties(odometry_regression_tiny_run PROPERTIES FIXTURES_SETUP odometry_regression_run
  FIXTURES_REQUIRED odometry_regression)
# Scores ESTIMATE (a trajectory of PASS_ROOT's survey) against the survey's ground truth by section and gates the
# report with check_ate.cmake: tests NAME_eval and NAME.
function(add_ate_gate name pass_root estimate gates requires)
  get_filename_component(_stem "${estimate}" NAME_WE)
  set(_report "${pass_root}/${_stem}.json")
  add_test(NAME ${name}_eval
    COMMAND rivermap-eval --gt "${pass_root}/survey/ground_truth/T_map_vlp32c.tum" --est "${estimate}"
            --labels "${pass_root}/survey/labels.csv" --json "${_report}")
  set_tests_properties(${name}_eval PROPERTIES FIXTURES_REQUIRED "${requires}" FIXTURES_SETUP ${name}_report)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DREPORT=${_report} "-DCHECKS=${gates}"
                                -P "${CMAKE_CURRENT_SOURCE_DIR}/check_ate.cmake")
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${name}_report)
endfunction()
set(_adjusted_gates "all:horizontal:0.032;short_cover:horizontal:0.022;long_cover:horizontal:0.028;all:vertical:0.031")
add_ate_gate(odometry_regression_tiny_adjusted "${_tiny}" "${_tiny}/adjusted.tum" "${_adjusted_gates}"
             odometry_regression_run)
add_ate_gate(odometry_regression_tiny_paper "${_tiny}" "${_tiny}/paper.tum"
             "all:horizontal:0.034;short_cover:horizontal:0.027;long_cover:horizontal:0.024;all:vertical:0.064"
             odometry_regression_run)
# The same chain on a second world and the harder profile: tiny in the river profile, world seed 2, sampling
# seed 1002 (deploy/figures' run tiny-river-w2, docs/figures.md). Measured 2026-12-20: 0.041 m overall, 0.045
# short cover, 0.050 long cover, 0.034 vertical; gated about 20 % above.
set(_river "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny_river_w2")
add_test(NAME odometry_regression_river_data
  COMMAND rivermap-sim --scenario tiny --profile river --world-seed 2 --seed 1002 --pass survey -o "${_river}")
set_tests_properties(odometry_regression_river_data PROPERTIES FIXTURES_SETUP odometry_regression_river
  PASS_REGULAR_EXPRESSION "profile river, seed 1002, world seed 2")
add_test(NAME odometry_regression_river_run
  COMMAND rivermap-odometry "${_river}/survey" -o "${_river}/gnss_slam.tum" --adjusted "${_river}/adjusted.tum")
set_tests_properties(odometry_regression_river_run PROPERTIES FIXTURES_REQUIRED odometry_regression_river
  FIXTURES_SETUP odometry_regression_river_run)
add_ate_gate(odometry_regression_river_adjusted "${_river}" "${_river}/adjusted.tum"
             "all:horizontal:0.05;short_cover:horizontal:0.055;long_cover:horizontal:0.06;all:vertical:0.041"
             odometry_regression_river_run)

# --from-odometry re-runs the adjustment from the written odom-frame poses (TUM precision): the same gates hold.
add_test(NAME odometry_cli_from_odometry
  COMMAND rivermap-odometry "${_tiny}/survey" --from-odometry "${_tiny}/odom.tum" --adjusted "${_tiny}/adjusted_again.tum")
set_tests_properties(odometry_cli_from_odometry PROPERTIES FIXTURES_REQUIRED odometry_regression_run
  FIXTURES_SETUP odometry_from_odometry)
add_ate_gate(odometry_cli_from_odometry_gates "${_tiny}" "${_tiny}/adjusted_again.tum" "${_adjusted_gates}"
             odometry_from_odometry)
add_test(NAME odometry_cli_from_odometry_missing
  COMMAND rivermap-odometry "${_tiny}/survey" --from-odometry "${_tiny}/no_such.tum" --adjusted "${_tiny}/x.tum")
set_tests_properties(odometry_cli_from_odometry_missing PROPERTIES WILL_FAIL TRUE FIXTURES_REQUIRED odometry_regression)

# rivermap-register on sweeps of the regression pass: a sweep against itself from a 0.3 m, 2 deg guess comes
# back to identity; a missing file is named in the error.
add_test(NAME odometry_register_cli_self
  COMMAND rivermap-register "${_tiny}/survey/lidar/vlp32c/001300.pcd" "${_tiny}/survey/lidar/vlp32c/001300.pcd"
          --guess 0.3 -0.2 0.05 0 0 2)
set_tests_properties(odometry_register_cli_self PROPERTIES FIXTURES_REQUIRED odometry_regression
  PASS_REGULAR_EXPRESSION "xyz_m -?0\\.00[0-9]+ -?0\\.00[0-9]+ -?0\\.00[0-9]+  rpy_deg -?0\\.0[0-9]+ -?0\\.0[0-9]+ -?0\\.0[0-9]+")
add_test(NAME odometry_register_cli_missing
  COMMAND rivermap-register "${_tiny}/nope.pcd" "${_tiny}/survey/lidar/vlp32c/001300.pcd")
set_tests_properties(odometry_register_cli_missing PROPERTIES FIXTURES_REQUIRED odometry_regression
  PASS_REGULAR_EXPRESSION "nope.pcd")
