#include "server/relocalization/in_memory_tiles.hpp"

#include <chrono>
#include <cmath>

#include "server/map_store/tile_search_file.hpp"
#include "shared/map/map_folder.hpp"

namespace rivermap::relocalization {

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

InMemoryTiles InMemoryTiles::fromMapFolder(const std::filesystem::path& map_folder, const map_store::MapTileConfig& config,
                                           TileLoadStats* stats, const Eigen::Vector2d& region_min_m,
                                           const Eigen::Vector2d& region_max_m) {
  const map::MapManifest manifest = map::readMapFolder(map_folder);
  InMemoryTiles tiles(map_store::tileGeometryOf(manifest));
  TileLoadStats local;
  for (const auto& entry : manifest.tiles) {
    const Eigen::Vector2d lower = map::tileLowerLeft_m(entry.id, manifest.tile_size_m);
    const Eigen::Vector2d upper = lower + Eigen::Vector2d::Constant(manifest.tile_size_m);
    if ((upper.array() < region_min_m.array()).any() || (lower.array() > region_max_m.array()).any()) continue;
    map_store::LoadedTile loaded = map_store::loadMapTile(map_folder, entry, tiles.geometry_, config, true);
    if (loaded.stored) {
      ++local.stored;
      local.stored_read_s += loaded.read_s;
    } else {
      local.read_s += loaded.read_s;
      local.build_s += loaded.build_s;
    }
    local.points += loaded.tile->inputPoints();
    tiles.add(std::move(loaded.tile));
  }
  local.tiles = tiles.size();
  local.memory_bytes = tiles.memoryBytes();
  if (stats) *stats = local;
  return tiles;
}

InMemoryTiles InMemoryTiles::fromPoints(const std::vector<Eigen::Vector3f>& points_map, const map_store::MapTileGeometry& geometry,
                                        const map_store::MapTileConfig& config, TileLoadStats* stats) {
  std::map<std::pair<std::int32_t, std::int32_t>, std::vector<Eigen::Vector3f>> cut;
  for (const auto& p : points_map) {
    if (!p.allFinite()) continue;
    const map::TileId id = map::tileOf(p.x(), p.y(), geometry.tile_size_m);
    cut[{id.ix, id.iy}].push_back(p);
  }
  InMemoryTiles tiles(geometry);
  TileLoadStats local;
  const auto start = Clock::now();
  for (const auto& [key, points] : cut) {
    tiles.add(std::make_shared<const map_store::MapTile>(map::TileId{key.first, key.second}, points, geometry, config));
    local.points += points.size();
  }
  local.build_s = secondsSince(start);
  local.tiles = tiles.size();
  local.memory_bytes = tiles.memoryBytes();
  if (stats) *stats = local;
  return tiles;
}

void InMemoryTiles::add(std::shared_ptr<const map_store::MapTile> tile) {
  const auto key = std::make_pair(tile->id().ix, tile->id().iy);
  tiles_[key] = std::move(tile);
}

void InMemoryTiles::tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                            std::vector<std::shared_ptr<const map_store::MapTile>>& out) {
  if (!min_m.allFinite() || !max_m.allFinite()) return;
  const double s = geometry_.tile_size_m;
  const auto x0 = static_cast<std::int64_t>(std::floor(min_m.x() / s)), x1 = static_cast<std::int64_t>(std::floor(max_m.x() / s));
  const auto y0 = static_cast<std::int64_t>(std::floor(min_m.y() / s)), y1 = static_cast<std::int64_t>(std::floor(max_m.y() / s));
  if ((x1 - x0 + 1) * (y1 - y0 + 1) > static_cast<std::int64_t>(4 * tiles_.size() + 64)) {  // a huge box: scan the map
    for (const auto& [key, tile] : tiles_)
      if (key.first >= x0 && key.first <= x1 && key.second >= y0 && key.second <= y1) out.push_back(tile);
    return;
  }
  for (std::int64_t y = y0; y <= y1; ++y)
    for (std::int64_t x = x0; x <= x1; ++x) {
      const auto it = tiles_.find({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
      if (it != tiles_.end()) out.push_back(it->second);
    }
}

std::size_t InMemoryTiles::memoryBytes() const {
  std::size_t bytes = 0;
  for (const auto& [key, tile] : tiles_) bytes += tile->memoryBytes();
  return bytes;
}

}  // namespace rivermap::relocalization
