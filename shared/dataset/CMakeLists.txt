# Dataset folders: pass manifest, frame indices, and a reader that checks every referenced file.
rivermap_library(dataset
  SOURCES pass_manifest.cpp frame_index.cpp pass_dataset.cpp
  PUBLIC_DEPS rivermap::io rivermap::geo
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
