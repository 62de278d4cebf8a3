# The shore's tile store and the per-tile search structures it hands out (MapTile: a point index with
# normals for the fine registration, a likelihood pyramid for the coarse search). Eigen only, no PCL.
rivermap_library(map_store
  SOURCES map_tile.cpp tile_point_index.cpp tile_likelihood_grid.cpp tile_search_file.cpp tile_files.cpp tile_store.cpp
  PUBLIC_DEPS rivermap::registration rivermap::map Eigen3::Eigen)
