#pragma once
// A map folder on disk (docs/map-format.md):
//   <map>/map.json                       MapManifest
//   <map>/pointcloud_map_metadata.yaml   Autoware's divided-map metadata
//   <map>/tiles/tile_<ix>_<iy>.pcd       binary PCD, x y z float32, map frame
//   <map>/tiles/tile_<ix>_<iy>.bt        OctoMap binary tree of the tile, in the tile frame (map minus the tile's
//                                        lower-left corner, z unchanged)
// What readers of a map (the tile store, the relocalizer, the client) need: the paths and the checks.
#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "shared/map/map_manifest.hpp"

namespace rivermap::map {

inline constexpr const char* kManifestFile = "map.json";
inline constexpr const char* kAutowareMetadataFile = "pointcloud_map_metadata.yaml";
inline constexpr const char* kTilesFolder = "tiles";

/// readMapManifest(<map>/map.json).
MapManifest readMapFolder(const std::filesystem::path& map_folder);

/// Recomputes the SHA-256 of the tile's PCD and .bt and compares them with the manifest's; throws InputError
/// naming the file when one is missing, unreadable or different ("... checksum mismatch: map.json has X, file is Y").
void verifyTile(const std::filesystem::path& map_folder, const TileEntry& tile);

/// The tile's points (map frame). Throws InputError naming the file when it cannot be read or its point count is
/// not the manifest's. Does not verify the checksum (call verifyTile first when the folder is not trusted).
std::vector<Eigen::Vector3f> readTilePoints(const std::filesystem::path& map_folder, const TileEntry& tile);

}  // namespace rivermap::map
