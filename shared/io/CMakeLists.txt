# File formats users already have tools for: PCD, TUM, CSV labels, JSON; atomic writes.
rivermap_library(io
  SOURCES atomic_file.cpp file_lock.cpp folder_exchange.cpp text_fields.cpp tum_trajectory.cpp json_file.cpp section_labels_csv.cpp lidar_pcd.cpp
  PUBLIC_DEPS rivermap::core nlohmann_json::nlohmann_json)
