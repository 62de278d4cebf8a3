#pragma once
// One tile's files as a map folder holds them (docs/map-format.md): its points as PCD, its OctoMap tree as
// .bt and its search structures (tile_search_file), written by the map builder and by a map update alike.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "server/map_store/map_tile.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::map_store {

/// Writes the tile's PCD (`points_map`, not empty), its tree (`bt`: the .bt file's bytes) and its search
/// structures into `folder`, each atomically, and fills `entry` in: file names, point count, checksums,
/// bounds. The version is the caller's to set.
void writeTileFiles(const std::filesystem::path& folder, map::TileEntry& entry, const std::vector<Eigen::Vector3f>& points_map,
                    const std::string& bt, const MapTileGeometry& geometry, const MapTileConfig& config);

}  // namespace rivermap::map_store
