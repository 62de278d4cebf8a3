# The replay of client/replay on real packets over loopback and real files: the real VLP-16 captures decoded
# live exactly as from the file, the pacing of a simulated capture pass, the faults, NMEA through a pty, and the
# program. Suites are named replay_* so that `ctest -R replay` selects them.
rivermap_gtest(test_replay
  SOURCES replay_units_test.cpp replay_real_capture_test.cpp replay_pacing_test.cpp replay_faults_test.cpp
          replay_gnss_test.cpp replay_cli_test.cpp
  DEPS rivermap::replay rivermap::sensors rivermap::sim rivermap::dataset)
add_dependencies(test_replay rivermap-replay)  # replay_Cli runs the program
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/serial_tests.cmake")

# The program on the shared real captures: its help, a whole replay with its summary, and bad input named.
set(_velodyne "${RIVERMAP_REAL_DATA_DIR}/velodyne")
set(_real "vlp16=${_velodyne}/vlp16_b.pcap:42368")  # to a port nobody listens on
add_test(NAME replay_cli_help COMMAND $<TARGET_FILE:rivermap-replay> --help)
set_tests_properties(replay_cli_help PROPERTIES PASS_REGULAR_EXPRESSION
  "--lidar.*--nmea-pty.*--nmea-udp.*--port-offset.*--rate.*--start-after.*--from.*--duration.*--drop.*--reorder.*\
--lidar-silence.*--gnss-silence.*--clock-jump")
add_test(NAME replay_cli_real_capture COMMAND $<TARGET_FILE:rivermap-replay> --lidar "${_real}" --rate 4)
set_tests_properties(replay_cli_real_capture PROPERTIES PASS_REGULAR_EXPRESSION
  "vlp16: sent 84 data \\+ 16 position packets to udp 127.0.0.1:42368/48308")
add_test(NAME replay_cli_missing_pass COMMAND $<TARGET_FILE:rivermap-replay> /nonexistent/survey)
set_tests_properties(replay_cli_missing_pass PROPERTIES PASS_REGULAR_EXPRESSION
  "error: /nonexistent/survey: no pass folder there")
add_test(NAME replay_cli_missing_capture COMMAND $<TARGET_FILE:rivermap-replay> --lidar "vlp16=/nonexistent.pcap:2368")
set_tests_properties(replay_cli_missing_capture PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --lidar vlp16=/nonexistent.pcap:2368: no capture file /nonexistent.pcap")
add_test(NAME replay_cli_unreadable_pcap
  COMMAND $<TARGET_FILE:rivermap-replay> --lidar "vlp16=${_velodyne}/params/VLP16db.yaml:2368")
set_tests_properties(replay_cli_unreadable_pcap PROPERTIES PASS_REGULAR_EXPRESSION
  "error: .*VLP16db.yaml: cannot read as a pcap capture")
add_test(NAME replay_cli_bad_drop COMMAND $<TARGET_FILE:rivermap-replay> --lidar "${_real}" --drop 2)
set_tests_properties(replay_cli_bad_drop PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --drop 2: a fraction of packets must lie in \\[0, 1\\]")
add_test(NAME replay_cli_bad_silence
  COMMAND $<TARGET_FILE:rivermap-replay> --lidar "${_real}" --lidar-silence vlp32c:1:2)
set_tests_properties(replay_cli_bad_silence PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --lidar-silence vlp32c: no LiDAR named 'vlp32c'")
# Exit codes: bad input is 1 (CLI11's own checks too), whatever the message.
add_test(NAME replay_cli_bad_rate_fails COMMAND $<TARGET_FILE:rivermap-replay> --lidar "${_real}" --rate -1)
set_tests_properties(replay_cli_bad_rate_fails PROPERTIES WILL_FAIL TRUE)
add_test(NAME replay_cli_not_a_number_fails COMMAND $<TARGET_FILE:rivermap-replay> --lidar "${_real}" --rate fast)
set_tests_properties(replay_cli_not_a_number_fails PROPERTIES WILL_FAIL TRUE)
