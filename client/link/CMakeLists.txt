# The boat's DDS link to the shore: scan uploads, corrections, tile requests and the local tile cache.
rivermap_library(link
  SOURCES shore_link.cpp tile_cache.cpp
  PUBLIC_DEPS rivermap::dds rivermap::map Eigen3::Eigen
  PRIVATE_DEPS rivermap::io nlohmann_json::nlohmann_json)
