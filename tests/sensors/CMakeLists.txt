# Suites are named sensors_* so that `ctest -R sensors` selects them.
rivermap_gtest(test_sensors_pcl
  SOURCES velodyne_pcl_test.cpp
  DEPS rivermap::sensors rivermap::pcl)
