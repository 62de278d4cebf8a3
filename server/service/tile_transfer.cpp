#include "server/service/tile_transfer.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::service {

std::vector<TileFileToSend> planTileTransfer(const map::MapManifest& manifest, const Eigen::Vector2d& center_m,
                                             double radius_m, const std::map<map::TileId, long long>& held) {
  std::vector<std::pair<double, const map::TileEntry*>> wanted;
  const double size = manifest.tile_size_m;
  for (const auto& tile : manifest.tiles) {
    const Eigen::Vector2d lower = map::tileLowerLeft_m(tile.id, size);
    const double dx = std::max({lower.x() - center_m.x(), 0.0, center_m.x() - (lower.x() + size)});
    const double dy = std::max({lower.y() - center_m.y(), 0.0, center_m.y() - (lower.y() + size)});
    const double distance = std::hypot(dx, dy);
    if (distance > radius_m) continue;
    const auto have = held.find(tile.id);
    if (have != held.end() && have->second >= tile.version) continue;
    wanted.emplace_back(distance, &tile);
  }
  std::stable_sort(wanted.begin(), wanted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<TileFileToSend> files;
  for (const auto& [distance, tile] : wanted) {
    files.push_back({tile->id, tile->version, TileFileKind::kPcd, tile->pcd, tile->pcd_sha256});
    files.push_back({tile->id, tile->version, TileFileKind::kOctomap, tile->bt, tile->bt_sha256});
  }
  return files;
}

std::size_t chunkCount(std::size_t bytes, std::size_t max_chunk_bytes) {
  return bytes == 0 ? 1 : (bytes + max_chunk_bytes - 1) / max_chunk_bytes;
}

}  // namespace rivermap::service
