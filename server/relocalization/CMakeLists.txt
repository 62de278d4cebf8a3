# Relocalization of a downsampled scan against the tiled base map: coarse branch and bound over x, y, yaw on
# the height band, LMedS point-to-plane ICP over the tiles, refusal of poor, ambiguous and degenerate matches.
rivermap_library(relocalization
  SOURCES scan_selection.cpp tile_set.cpp coarse_matcher.cpp match_cost.cpp valley_profile.cpp relocalizer.cpp in_memory_tiles.cpp
  PUBLIC_DEPS rivermap::map_store rivermap::registration rivermap::map Eigen3::Eigen)
