# Suites are named sensors_* so that `ctest -R sensors` selects them.
rivermap_gtest(test_sensors_pcl
  SOURCES velodyne_pcl_test.cpp
  DEPS rivermap::sensors rivermap::pcl)
rivermap_gtest(test_sensors
  SOURCES velodyne_decoder_test.cpp velodyne_calibration_test.cpp velodyne_capture_test.cpp
  DEPS rivermap::sensors PkgConfig::PCAP)
# gpsfake runs a real gpsd on a port of the test's own; each test stops its processes (timeout as a backstop).
rivermap_gtest(test_sensors_gpsd
  SOURCES gpsd_client_test.cpp
  DEPS rivermap::sensors)
