# Scan registration shared by the onboard odometry and the shore relocalizer: a voxel point map with plane
# normals, LMedS ICP (point-to-point / point-to-plane) and the degeneracy analysis of its normal equations.
rivermap_library(registration
  SOURCES local_map.cpp degeneracy.cpp lmeds_icp.cpp water_plane.cpp water_level.cpp translation_search.cpp
  PUBLIC_DEPS Eigen3::Eigen)
