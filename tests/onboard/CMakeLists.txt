# The onboard runtime: its parts against hand-built values (test_onboard), and the live path end to end on
# the simulated tiny survey kept as Velodyne captures (rivermap-replay's UDP packets, a real gpsd on the
# replay's pty, the live client, the shore server): the live boat against the recorded replay, and each
# sensor fault of docs/live-boat.md. Suites are named onboard_*. The live runs take real time (165 s and
# 55 s): they run one at a time and beside nothing else that counts seconds.
rivermap_gtest(test_onboard SOURCES onboard_units_test.cpp DEPS rivermap::onboard)

set(_onboard "${PROJECT_BINARY_DIR}/tests/onboard")
set(_tiny "${_onboard}/tiny_capture")
add_test(NAME onboard_tiny_capture_data
  COMMAND rivermap-sim --scenario tiny --pass survey --lidar-format capture -o "${_tiny}")
set_tests_properties(onboard_tiny_capture_data PROPERTIES FIXTURES_SETUP onboard_tiny TIMEOUT 600)

# The live receiver against the file decoder: the tiny capture and the shared real VLP-16 captures over UDP.
add_executable(test_onboard_decode onboard_decode_test.cpp)
rivermap_target_defaults(test_onboard_decode)
target_link_libraries(test_onboard_decode PRIVATE rivermap::onboard GTest::gtest_main)
target_compile_definitions(test_onboard_decode PRIVATE RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  RIVERMAP_REAL_DATA_DIR="${RIVERMAP_REAL_DATA_DIR}")
gtest_discover_tests(test_onboard_decode DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED onboard_tiny
  ENVIRONMENT "RIVERMAP_LIVE_PASS=${_tiny}/survey")

# One live boat, no server: GNSS and odometry only, so that it compares with the recorded replay sweep for sweep.
# Alone (RUN_SERIAL): beside the other tests of a CI run it fell behind once and dropped a diagonal sweep
# (2026-12-22), and its event log then no longer replayed to the same poses (9.3 mm apart).
add_test(NAME onboard_live_tiny
  COMMAND rivermap-fleet --live --boat "boat-1=${_tiny}/survey" --out "${_onboard}/live" --port-offset 300)
set_tests_properties(onboard_live_tiny PROPERTIES FIXTURES_REQUIRED onboard_tiny FIXTURES_SETUP onboard_live
  TIMEOUT 400 RUN_SERIAL TRUE)
add_executable(test_onboard_live onboard_live_test.cpp)
rivermap_target_defaults(test_onboard_live)
target_link_libraries(test_onboard_live PRIVATE rivermap::onboard rivermap::eval GTest::gtest_main)
target_compile_definitions(test_onboard_live PRIVATE RIVERMAP_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
  RIVERMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_onboard_live DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 400 FIXTURES_REQUIRED onboard_live
  ENVIRONMENT "RIVERMAP_ONBOARD_DIR=${_onboard}")

# The faults, on the first 50 s after the LiDARs come up, against the server on the tiny map (tests/service).
set(_faults
  --replay-arg=--drop --replay-arg=0.05 --replay-arg=--reorder --replay-arg=0.02
  --replay-arg=--lidar-silence --replay-arg=vlp32c:20:24
  --replay-arg=--gnss-silence --replay-arg=28:36
  --replay-arg=--lidar-silence --replay-arg=vlp32c:40:43 --replay-arg=--lidar-silence --replay-arg=vlp16:40:43
  --replay-arg=--gnss-silence --replay-arg=40:43
  --replay-arg=--clock-jump --replay-arg=vlp32c:47:2.5)
add_test(NAME onboard_live_faults
  COMMAND rivermap-fleet --live --map "${PROJECT_BINARY_DIR}/tests/service/tiny_map_gt" --boat "boat-1=${_tiny}/survey"
          --frames 500 --every 20 --out "${_onboard}/faults" --port-offset 340 ${_faults})
set_tests_properties(onboard_live_faults PROPERTIES FIXTURES_REQUIRED "onboard_tiny;service_tiny_map_gt"
  FIXTURES_SETUP onboard_faults TIMEOUT 300 RUN_SERIAL TRUE)
add_executable(test_onboard_faults onboard_faults_test.cpp)
rivermap_target_defaults(test_onboard_faults)
target_link_libraries(test_onboard_faults PRIVATE rivermap::dataset rivermap::eval rivermap::idl GTest::gtest_main)
gtest_discover_tests(test_onboard_faults DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED onboard_faults
  ENVIRONMENT "RIVERMAP_ONBOARD_DIR=${_onboard}")
