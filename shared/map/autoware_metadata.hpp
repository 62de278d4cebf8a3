#pragma once
// pointcloud_map_metadata.yaml: the metadata Autoware's divided point cloud map loader reads
// (autoware_map_loader, load_pcd_metadata in src/pointcloud_map_loader/utils.cpp):
//   x_resolution: 50.0
//   y_resolution: 50.0
//   tile_-1_0.pcd: [-50, 0]
// Keys other than the two resolutions are PCD *file names*: the loader matches them against the last path
// component of every .pcd it finds in pcd_paths_or_directory (not recursive), so point it at <map>/tiles.
// The corners are read as std::vector<int>: they must be integers, hence whole-metre tile sizes.
#include <filesystem>
#include <string>
#include <vector>

#include "shared/map/tile_id.hpp"

namespace rivermap::map {

/// The file's text for these tiles (sorted as given), tile size a whole number of metres.
std::string autowareMetadataText(const std::vector<TileId>& tiles, double tile_size_m);
/// Atomic.
void writeAutowareMetadata(const std::filesystem::path& path, const std::vector<TileId>& tiles, double tile_size_m);

}  // namespace rivermap::map
