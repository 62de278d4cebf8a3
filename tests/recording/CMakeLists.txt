# The recorder of client/recording on real files: rotation by time and size read back through PcapReader and as
# NMEA lines, files that appear only when complete, the disk budget, I/O errors, and the hot path's allocations.
# Suites are named recording_*.
rivermap_gtest(test_recording
  SOURCES recording_name_test.cpp recorder_rotation_test.cpp recorder_budget_test.cpp recorder_errors_test.cpp
          recorder_hot_path_test.cpp
  DEPS rivermap::recording PkgConfig::PCAP)
