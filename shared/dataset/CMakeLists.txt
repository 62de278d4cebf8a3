# Dataset folders: pass manifest, frame indices, and a reader that checks every referenced file; a LiDAR may be
# kept as PCD sweeps or as its Velodyne capture (decoded by shared/velodyne).
rivermap_library(dataset
  SOURCES pass_manifest.cpp frame_index.cpp pass_dataset.cpp
  PUBLIC_DEPS rivermap::io rivermap::geo
  PRIVATE_DEPS rivermap::velodyne nlohmann_json::nlohmann_json)
