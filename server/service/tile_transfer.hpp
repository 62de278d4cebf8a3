#pragma once
// Which tile files a boat gets for a tile request, and how a file is cut into chunks: only tiles meeting
// the requested disc whose version the boat does not hold already (missing or older), both files of each.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "shared/map/map_manifest.hpp"

namespace rivermap::service {

enum class TileFileKind { kPcd, kOctomap };

struct TileFileToSend {
  map::TileId tile;
  long long version = 0;
  TileFileKind kind = TileFileKind::kPcd;
  std::string relative_path;  ///< in the map folder
  std::string sha256;
};

/// `held`: the versions the boat names. Sorted by distance from the centre, nearest first.
std::vector<TileFileToSend> planTileTransfer(const map::MapManifest& manifest, const Eigen::Vector2d& center_m,
                                             double radius_m, const std::map<map::TileId, long long>& held);

/// Number of chunks of at most `max_chunk_bytes` for a file of `bytes` (at least 1, also for an empty file).
std::size_t chunkCount(std::size_t bytes, std::size_t max_chunk_bytes);

}  // namespace rivermap::service
