# Unit tests of rivermap::eval on synthetic trajectories perturbed by known amounts, and CLI tests.
rivermap_gtest(test_eval
  SOURCES error_stats_test.cpp association_test.cpp evaluation_test.cpp outputs_test.cpp
  DEPS rivermap::eval)

# CLI tests. A test with a PASS_REGULAR_EXPRESSION ignores the exit status, so each error case is two tests:
# one that the program fails (WILL_FAIL), one that its message names the file.
set(_eval_data "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(_eval_out "${CMAKE_CURRENT_BINARY_DIR}/cli")
set(_eval "$<TARGET_FILE:rivermap-eval>")

function(rivermap_eval_cli_test name regex)
  add_test(NAME ${name} COMMAND ${_eval} ${ARGN})
  if(regex STREQUAL "FAILS")
    set_tests_properties(${name} PROPERTIES WILL_FAIL TRUE)
  elseif(NOT regex STREQUAL "SUCCEEDS")
    set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${regex}")
  endif()
endfunction()

set(_eval_full --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --labels ${_eval_data}/labels.csv
               --gnss ${_eval_data}/run.nmea --json ${_eval_out}/report.json --png ${_eval_out}/plot.png)
rivermap_eval_cli_test(eval_cli_help "--labels.*--align.*RPE 100m" --help)
rivermap_eval_cli_test(eval_cli_full_run SUCCEEDS ${_eval_full})
rivermap_eval_cli_test(eval_cli_table
  "\nlong_cover +0\\.050 +0\\.050 +0\\.050 +0\\.050 +0\\.200 +0\\.200 .* 20\n" ${_eval_full})
rivermap_eval_cli_test(eval_cli_se3 "alignment se3" --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --align se3)
rivermap_eval_cli_test(eval_cli_missing_file FAILS --gt ${_eval_data}/missing.tum --est ${_eval_data}/est.tum)
rivermap_eval_cli_test(eval_cli_missing_file_message "missing\\.tum: cannot open"
  --gt ${_eval_data}/missing.tum --est ${_eval_data}/est.tum)
rivermap_eval_cli_test(eval_cli_malformed_tum FAILS --gt ${_eval_data}/gt.tum --est ${_eval_data}/malformed.tum)
rivermap_eval_cli_test(eval_cli_malformed_tum_message "malformed\\.tum:3: field x: 'zero'"
  --gt ${_eval_data}/gt.tum --est ${_eval_data}/malformed.tum)
rivermap_eval_cli_test(eval_cli_no_overlap FAILS --gt ${_eval_data}/gt.tum --est ${_eval_data}/no_overlap.tum)
rivermap_eval_cli_test(eval_cli_no_overlap_message "no_overlap\\.tum against .*gt\\.tum: no estimated pose overlaps"
  --gt ${_eval_data}/gt.tum --est ${_eval_data}/no_overlap.tum)
rivermap_eval_cli_test(eval_cli_bad_labels FAILS
  --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --labels ${_eval_data}/gt.tum)
rivermap_eval_cli_test(eval_cli_bad_labels_message "gt\\.tum:1: expected header"
  --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --labels ${_eval_data}/gt.tum)
rivermap_eval_cli_test(eval_cli_missing_gnss_message "missing\\.nmea: cannot open"
  --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --gnss ${_eval_data}/missing.nmea)
rivermap_eval_cli_test(eval_cli_bad_alignment FAILS --gt ${_eval_data}/gt.tum --est ${_eval_data}/est.tum --align sim3)
rivermap_eval_cli_test(eval_cli_missing_est FAILS --gt ${_eval_data}/gt.tum)

# gtest_discover_tests names the cases Suite.Case; this one entry runs them all so "ctest -R eval" covers them.
add_test(NAME eval_unit_tests COMMAND test_eval)
