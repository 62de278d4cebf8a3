# Scan-matching odometry: the paper's sampling, a voxel local map, LMedS ICP with degeneracy handling.
rivermap_library(odometry
  SOURCES scan_preprocessor.cpp local_map.cpp degeneracy.cpp lmeds_icp.cpp lidar_odometry.cpp
  PUBLIC_DEPS rivermap::io Eigen3::Eigen)
