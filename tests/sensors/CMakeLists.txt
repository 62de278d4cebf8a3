# Suites are named sensors_* so that `ctest -R sensors` selects them.
rivermap_gtest(test_sensors
  SOURCES live_input_test.cpp recording_import_test.cpp
  DEPS rivermap::sensors PkgConfig::PCAP)
# gpsfake runs a real gpsd on a port of the test's own; each test stops its processes (timeout as a backstop).
rivermap_gtest(test_sensors_gpsd
  SOURCES gpsd_client_test.cpp
  DEPS rivermap::sensors)

# The import CLI end to end on a real capture, its help, and a bad model named in the error.
set(_velodyne "${RIVERMAP_REAL_DATA_DIR}/velodyne")
add_test(NAME sensors_import_cli_real_capture
  COMMAND $<TARGET_FILE:rivermap-import> -q
          --lidar "vlp16=VLP-16:${_velodyne}/vlp16_example.pcap:${_velodyne}/params/VLP16db.yaml"
          --mount vlp16=0.6,0,1.6,0,0.3826834,0,0.9238795 -o "${CMAKE_CURRENT_BINARY_DIR}/imported/example")
set_tests_properties(sensors_import_cli_real_capture PROPERTIES PASS_REGULAR_EXPRESSION
  "vlp16 \\(VLP-16, calibration file\\): 2 frames, 31630 points.*84 data, 0 position")
add_test(NAME sensors_import_cli_help COMMAND $<TARGET_FILE:rivermap-import> --help)
set_tests_properties(sensors_import_cli_help PROPERTIES PASS_REGULAR_EXPRESSION
  "microseconds past the hour.*--lidar.*--lidar-clock")
add_test(NAME sensors_import_cli_bad_model
  COMMAND $<TARGET_FILE:rivermap-import> --lidar "x=VLP-64:${_velodyne}/vlp16_example.pcap" -o "${CMAKE_CURRENT_BINARY_DIR}/imported/bad")
set_tests_properties(sensors_import_cli_bad_model PROPERTIES PASS_REGULAR_EXPRESSION "error: --lidar x=VLP-64.*is not VLP-16")
