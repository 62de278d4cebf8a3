# The shore service end to end: rivermap-server started by the tests as a separate process, boats in the
# test process, real DDS on loopback with a discovery tag per test. Suites are named service_*.
rivermap_gtest(test_service SOURCES service_test.cpp tile_cache_test.cpp DEPS rivermap::link rivermap::io)
add_dependencies(test_service rivermap-server rivermap-map)

# The whole loop on tiny, three boats through rivermap-fleet (the navigation pass from its start, the
# navigation pass from sweep 300, and the survey itself), each scored per section kind. Two maps of the
# tiny survey:
#  - from its ground truth: isolates the service (uploads, relocalization, corrections by scan time) from
#    the error of the offline trajectory the map is built from; at twice the sensor rate (--rate 2: the
#    localizer applies corrections by scan time; measured 2026-12-22 at rate 2: 1.6-1.8 cm overall, 0.7-1.0 cm
#    long cover, as at rate 1, in half the 161 s) with an upload every 50 sweeps (every 100 sweeps left 11-16 cm
#    in tiny's 120 m cover). The issue asks 10 cm in the long cover; measured
#    6.6-8.3 cm, and 6.6-11.6 cm after the relocalizer's stricter inlier check: gated at 15 cm;
#  - from its least-squares trajectory (tests/odometry's regression run): the product chain, whose long
#    cover inherits that trajectory's error there (docs/service.md has both); gated above its measured spread.
# The fleets run one at a time (RUN_SERIAL): each loads both cores, and the restart test counts seconds.
set(_tiny "${PROJECT_BINARY_DIR}/tests/odometry/regression_tiny")
set(_service "${PROJECT_BINARY_DIR}/tests/service")
add_test(NAME service_tiny_map_ground_truth
  COMMAND rivermap-map build --pass "${_tiny}/survey:ground-truth" -o "${_service}/tiny_map_gt" -q)
set_tests_properties(service_tiny_map_ground_truth PROPERTIES FIXTURES_REQUIRED odometry_regression
  FIXTURES_SETUP service_tiny_map_gt TIMEOUT 300)
add_test(NAME service_tiny_map_adjusted
  COMMAND rivermap-map build --pass "${_tiny}/survey:${_tiny}/adjusted.tum" -o "${_service}/tiny_map" -q)
set_tests_properties(service_tiny_map_adjusted PROPERTIES FIXTURES_REQUIRED odometry_regression_run
  FIXTURES_SETUP service_tiny_map TIMEOUT 300)

set(_boats --boat "boat-1=${_tiny}/navigation" --boat "boat-2=${_tiny}/navigation@300" --boat "boat-3=${_tiny}/survey")
add_test(NAME service_fleet_three_boats_tiny
  COMMAND rivermap-fleet --map "${_service}/tiny_map_gt" --out "${_service}/fleet" --rate 2 --every 50 ${_boats})
set_tests_properties(service_fleet_three_boats_tiny PROPERTIES FIXTURES_REQUIRED service_tiny_map_gt
  FIXTURES_SETUP service_fleet TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME service_fleet_three_boats_tiny_product_chain
  COMMAND rivermap-fleet --map "${_service}/tiny_map" --out "${_service}/fleet_chain" ${_boats}
          --map-changes "${_service}/fleet_chain/map_changes.json")
set_tests_properties(service_fleet_three_boats_tiny_product_chain PROPERTIES FIXTURES_REQUIRED service_tiny_map
  FIXTURES_SETUP service_fleet_chain TIMEOUT 600 RUN_SERIAL TRUE)
# Gates, overall and in the long cover. The fleet runs over real DDS with real timing, so when a correction lands
# differs from run to run. Measured 2026-12-20 (sim at the sensor's own beams, causal localizer): ground-truth
# map 1.7-1.8 cm overall, 0.7-1.2 cm long cover; product chain 2.0-2.4 cm overall, 1.0-1.7 cm long cover. An
# overall gate was missing: a boat that started 70 m back at the pass's first baseline passed (2.1 m overall,
# 1 cm in the long cover).
foreach(boat boat-1 boat-2 boat-3)
  add_test(NAME service_fleet_${boat}_ate
    COMMAND ${CMAKE_COMMAND} -DREPORT=${_service}/fleet/${boat}.eval.json
            "-DCHECKS=all:horizontal:0.04;long_cover:horizontal:0.04" -P "${PROJECT_SOURCE_DIR}/tests/odometry/check_ate.cmake")
  set_tests_properties(service_fleet_${boat}_ate PROPERTIES FIXTURES_REQUIRED service_fleet)
  add_test(NAME service_fleet_chain_${boat}_ate
    COMMAND ${CMAKE_COMMAND} -DREPORT=${_service}/fleet_chain/${boat}.eval.json
            "-DCHECKS=all:horizontal:0.05;long_cover:horizontal:0.05" -P "${PROJECT_SOURCE_DIR}/tests/odometry/check_ate.cmake")
  set_tests_properties(service_fleet_chain_${boat}_ate PROPERTIES FIXTURES_REQUIRED service_fleet_chain)
endforeach()

# The server is killed (SIGKILL) 8 s into a run and back 4 s later: both boats sail on, are answered
# before the kill and again after the restart, and nothing is answered while it is down.
add_test(NAME service_fleet_server_restart
  COMMAND rivermap-fleet --map "${_service}/tiny_map_gt" --out "${_service}/restart" --rate 2 --every 20
          --restart-server-after 8 --server-down 4
          --boat "boat-1=${_tiny}/navigation" --boat "boat-2=${_tiny}/survey")
set_tests_properties(service_fleet_server_restart PROPERTIES FIXTURES_REQUIRED service_tiny_map_gt
  FIXTURES_SETUP service_restart TIMEOUT 600 RUN_SERIAL TRUE)
foreach(boat boat-1 boat-2)
  add_test(NAME service_fleet_restart_${boat}_corrected_again
    COMMAND ${CMAKE_COMMAND} -DCSV=${_service}/restart/${boat}.tum.corrections.csv -DBEFORE_S=7 -DDOWN_FROM_S=9.5
            -DDOWN_TO_S=11.5 -DAFTER_S=14 -P "${CMAKE_CURRENT_SOURCE_DIR}/check_restart.cmake")
  set_tests_properties(service_fleet_restart_${boat}_corrected_again PROPERTIES FIXTURES_REQUIRED service_restart)
endforeach()

# The map changes the server saw in the product-chain fleet (rivermap-fleet --map-changes), against the world.
add_executable(test_service_map_changes fleet_map_changes_test.cpp)
rivermap_target_defaults(test_service_map_changes)
target_link_libraries(test_service_map_changes PRIVATE rivermap::sim rivermap::io nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(test_service_map_changes DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED service_fleet_chain
  ENVIRONMENT "RIVERMAP_BUILD_DIR=${PROJECT_BINARY_DIR}")

# The map kept current by the fleet (docs/service.md, Map updates): tiny's navigation pass sailed by three
# boats on 2023-08-30, and again on 2023-08-31 (tiny_two_days.json: the same world, the next day's pass
# seeing the navigation pass's scene), on the server's own copy of the product map with --apply-map-changes.
# Day 1 changes nothing (one day); day 2 makes the moored boats that came or went persistent, written at the
# server's stop as map version 2; day 3 sails on that version.
set(_update "${_service}/map_update")
set(_day1_boats --boat "boat-1=${_tiny}/navigation" --boat "boat-2=${_tiny}/navigation@300" --boat "boat-3=${_tiny}/navigation@150")
set(_day2 "${_update}/passes/navigation-day2")
set(_day2_boats --boat "boat-1=${_day2}" --boat "boat-2=${_day2}@300" --boat "boat-3=${_day2}@150")
set(_update_fleet --every 50 --map "${_update}/map" --map-changes "${_update}/map_changes.json")
add_test(NAME service_map_update_next_day_pass
  COMMAND rivermap-sim --scenario "${CMAKE_CURRENT_SOURCE_DIR}/tiny_two_days.json" --pass navigation-day2 -o "${_update}/passes")
set_tests_properties(service_map_update_next_day_pass PROPERTIES FIXTURES_SETUP service_map_update_pass TIMEOUT 300)
add_test(NAME service_map_update_copy
  COMMAND ${CMAKE_COMMAND} -DFROM=${_service}/tiny_map -DTO=${_update}/map -P "${CMAKE_CURRENT_SOURCE_DIR}/fresh_copy.cmake")
set_tests_properties(service_map_update_copy PROPERTIES FIXTURES_REQUIRED service_tiny_map FIXTURES_SETUP service_map_update_copy)
add_test(NAME service_map_update_day1
  COMMAND rivermap-fleet ${_update_fleet} --apply-map-changes --out "${_update}/day1" ${_day1_boats})
set_tests_properties(service_map_update_day1 PROPERTIES FIXTURES_REQUIRED service_map_update_copy
  FIXTURES_SETUP service_map_update_day1 TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME service_map_update_day2
  COMMAND rivermap-fleet ${_update_fleet} --keep-map-changes --apply-map-changes --out "${_update}/day2" ${_day2_boats})
set_tests_properties(service_map_update_day2 PROPERTIES FIXTURES_REQUIRED "service_map_update_day1;service_map_update_pass"
  FIXTURES_SETUP service_map_update_day2 TIMEOUT 600 RUN_SERIAL TRUE)
add_test(NAME service_map_update_day3
  COMMAND rivermap-fleet ${_update_fleet} --keep-map-changes --out "${_update}/day3" ${_day2_boats})
set_tests_properties(service_map_update_day3 PROPERTIES FIXTURES_REQUIRED service_map_update_day2
  FIXTURES_SETUP service_map_update_day3 TIMEOUT 600 RUN_SERIAL TRUE)
add_executable(test_service_map_update fleet_map_update_test.cpp)
rivermap_target_defaults(test_service_map_update)
target_link_libraries(test_service_map_update PRIVATE rivermap::sim rivermap::map rivermap::io nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(test_service_map_update DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED service_map_update_day3
  ENVIRONMENT "RIVERMAP_BUILD_DIR=${PROJECT_BINARY_DIR}")
# The boats corrected against version 1 (day 2) and version 2 (day 3): gated as the product-chain fleet.
foreach(day day2 day3)
  foreach(boat boat-1 boat-2 boat-3)
    add_test(NAME service_map_update_${day}_${boat}_ate
      COMMAND ${CMAKE_COMMAND} -DREPORT=${_update}/${day}/${boat}.eval.json
              "-DCHECKS=all:horizontal:0.05;long_cover:horizontal:0.05" -P "${PROJECT_SOURCE_DIR}/tests/odometry/check_ate.cmake")
    set_tests_properties(service_map_update_${day}_${boat}_ate PROPERTIES FIXTURES_REQUIRED service_map_update_day3)
  endforeach()
endforeach()
