# The Velodyne stack of shared/velodyne: decoder, calibration, clock, captures (hand-built and the real ones in
# ../shared/data/real/velodyne), and PCL's VLPGrabber as a reference. Suites are named velodyne_*.
rivermap_gtest(test_velodyne
  SOURCES velodyne_decoder_test.cpp velodyne_calibration_test.cpp velodyne_capture_test.cpp velodyne_writer_test.cpp
  DEPS rivermap::velodyne PkgConfig::PCAP)
rivermap_gtest(test_velodyne_pcl
  SOURCES velodyne_pcl_test.cpp
  DEPS rivermap::velodyne rivermap::pcl)
