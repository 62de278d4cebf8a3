# The map folder format: tile addressing, map.json, Autoware's metadata, tile checksums. Read by the shore
# server and (later) the client, so it stays free of PCL and OctoMap; OpenSSL's libcrypto does SHA-256.
rivermap_library(map
  SOURCES tile_id.cpp sha256.cpp map_manifest.cpp autoware_metadata.cpp map_folder.cpp
  PUBLIC_DEPS rivermap::core rivermap::io rivermap::geo Eigen3::Eigen
  PRIVATE_DEPS OpenSSL::Crypto nlohmann_json::nlohmann_json)
