# Scan-matching odometry: the paper's sampling and deskew, then LMedS ICP against a local voxel map
# (shared/registration) with the motion model, degeneracy handling and the water-level prior.
rivermap_library(odometry
  SOURCES scan_preprocessor.cpp lidar_odometry.cpp
  PUBLIC_DEPS rivermap::io rivermap::registration Eigen3::Eigen)
