# PCL appears here only, as the reference implementation the PCD code must agree with.
rivermap_gtest(test_io
  SOURCES test_lidar_pcd.cpp test_lidar_pcd_pcl.cpp test_tum_trajectory.cpp test_section_labels_csv.cpp test_file_lock.cpp
  DEPS rivermap::io rivermap::pcl)
