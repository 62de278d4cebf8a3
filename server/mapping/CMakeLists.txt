# Map building from survey passes (deliverable 1 of issue 5) and map accuracy against the simulator's true
# surfaces (deliverable 2). OctoMap stays inside occupancy_tiles.cpp; no header here includes it.
rivermap_library(mapping
  SOURCES map_build_config.cpp projection_match.cpp survey_pass.cpp sweep_projector.cpp voxel_centroids.cpp
          occupancy_tiles.cpp map_builder.cpp map_folder_writer.cpp box_index.cpp section_lookup.cpp map_accuracy.cpp
  PUBLIC_DEPS rivermap::map rivermap::dataset rivermap::sim rivermap::io rivermap::registration
  PRIVATE_DEPS rivermap::map_store rivermap::eval rivermap::nmea rivermap::octomap nlohmann_json::nlohmann_json)
