#include "server/map_store/tile_store.hpp"

#include <cmath>
#include <stdexcept>

#include "server/map_store/map_tile.hpp"
#include "server/map_store/tile_search_file.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::map_store {

TileStore::TileStore(std::filesystem::path map_folder, TileStoreConfig config)
    : folder_(std::move(map_folder)), config_(config) {
  manifest_ = std::make_shared<const map::MapManifest>(map::readMapFolder(folder_));
  geometry_ = tileGeometryOf(*manifest_);
  stats_.tiles_in_map = manifest_->tiles.size();
}

std::shared_ptr<const map::MapManifest> TileStore::manifest() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return manifest_;
}

std::size_t TileStore::reload() {
  auto next = std::make_shared<const map::MapManifest>(map::readMapFolder(folder_));
  const MapTileGeometry geometry = tileGeometryOf(*next);
  if (geometry.tile_size_m != geometry_.tile_size_m || geometry.band_min_z_m != geometry_.band_min_z_m ||
      geometry.band_max_z_m != geometry_.band_max_z_m)
    throw std::invalid_argument(folder_.string() + ": the map's tile size or height band changed; restart the server to serve it");
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t dropped = 0;
  for (auto it = loaded_.begin(); it != loaded_.end();) {
    const map::TileEntry* entry = next->findTile(it->first);
    const auto current = it++;
    if (entry && entry->version == current->second.version && entry->pcd_sha256 == current->second.pcd_sha256) continue;
    dropSlot(current);  // readers holding the old tile keep it until they let go
    ++dropped;
  }
  manifest_ = std::move(next);
  stats_.tiles_in_map = manifest_->tiles.size();
  return dropped;
}

void TileStore::dropSlot(std::map<map::TileId, Entry>::iterator slot) {
  stats_.memory_bytes -= slot->second.bytes;
  lru_.erase(slot->second.lru);
  loaded_.erase(slot);
}

// The stored search structures when the map has them for this server's settings (a file read); else the
// tile's points, built into them here.
std::shared_ptr<const MapTile> TileStore::load(const map::TileEntry& entry) {
  LoadedTile loaded = loadMapTile(folder_, entry, geometry_, config_.tile, config_.verify_checksums);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++(loaded.stored ? stats_.search_read : stats_.search_built);
  stats_.search_stale += loaded.stale ? 1 : 0;
  return std::move(loaded.tile);
}

std::shared_ptr<const MapTile> TileStore::tile(map::TileId id) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto found = loaded_.find(id);
  if (found != loaded_.end()) {
    lru_.splice(lru_.begin(), lru_, found->second.lru);
    ++stats_.hits;
    const auto future = found->second.tile;
    lock.unlock();
    return future.get();  // waits when another reader is still loading it
  }
  const std::shared_ptr<const map::MapManifest> manifest = manifest_;  // the entry stays valid across a reload
  const map::TileEntry* entry = manifest->findTile(id);
  if (entry == nullptr) return nullptr;

  std::promise<std::shared_ptr<const MapTile>> promise;
  Entry& slot = loaded_[id];
  slot.tile = promise.get_future().share();
  lru_.push_front(id);
  slot.lru = lru_.begin();
  slot.load_id = ++loads_begun_;
  slot.version = entry->version;
  slot.pcd_sha256 = entry->pcd_sha256;
  const std::uint64_t load_id = slot.load_id;
  lock.unlock();

  // The slot, unless a reload dropped it while the tile was read.
  const auto ours = [&]() {
    const auto it = loaded_.find(id);
    return it != loaded_.end() && it->second.load_id == load_id ? it : loaded_.end();
  };
  const auto started = std::chrono::steady_clock::now();
  std::shared_ptr<const MapTile> tile;
  try {
    tile = load(*entry);
  } catch (...) {
    promise.set_exception(std::current_exception());
    lock.lock();
    if (const auto it = ours(); it != loaded_.end()) dropSlot(it);
    ++stats_.failures;
    // A reload while the tile was read replaced its files (a map update): the new version's, once more.
    const bool replaced = manifest_ != manifest;
    lock.unlock();
    if (replaced) return this->tile(id);
    throw;
  }
  promise.set_value(tile);
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();

  lock.lock();
  ++stats_.loads;
  stats_.load_ms_total += load_ms;
  if (const auto it = ours(); it != loaded_.end()) {
    it->second.bytes = tile->memoryBytes();
    stats_.memory_bytes += it->second.bytes;
    evictOverBudget();
  }
  return tile;
}

void TileStore::evictOverBudget() {
  // From the least recently used end; never the most recent tile (the one just asked for), never one that is
  // still loading. Readers holding an evicted tile keep it alive until they let go.
  auto it = lru_.end();
  while (stats_.memory_bytes > config_.memory_budget_bytes && it != lru_.begin()) {
    --it;
    if (it == lru_.begin()) break;
    const auto entry = loaded_.find(*it);
    if (entry->second.tile.wait_for(std::chrono::seconds(0)) != std::future_status::ready) continue;
    ++stats_.evictions;
    it = std::next(it);  // dropSlot erases the list node `it` pointed at
    dropSlot(entry);
  }
}

std::vector<map::TileId> TileStore::tileIdsAround(const Eigen::Vector2d& center_m, double radius_m) const {
  std::vector<map::TileId> ids;
  if (!center_m.allFinite() || !std::isfinite(radius_m) || radius_m < 0.0) return ids;
  const auto manifest = this->manifest();
  const double size = manifest->tile_size_m;
  for (const auto& tile : manifest->tiles) {
    const Eigen::Vector2d lower = map::tileLowerLeft_m(tile.id, size);
    // Distance from the centre to the tile's square.
    const double dx = std::max({lower.x() - center_m.x(), 0.0, center_m.x() - (lower.x() + size)});
    const double dy = std::max({lower.y() - center_m.y(), 0.0, center_m.y() - (lower.y() + size)});
    if (dx * dx + dy * dy <= radius_m * radius_m) ids.push_back(tile.id);
  }
  return ids;
}

void TileStore::tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                        std::vector<std::shared_ptr<const MapTile>>& out) {
  const auto manifest = this->manifest();
  const double size = manifest->tile_size_m;
  for (const auto& entry : manifest->tiles) {
    const Eigen::Vector2d lower = map::tileLowerLeft_m(entry.id, size);
    if (lower.x() > max_m.x() || lower.x() + size < min_m.x() || lower.y() > max_m.y() || lower.y() + size < min_m.y())
      continue;
    if (auto t = tile(entry.id)) out.push_back(std::move(t));
  }
}

std::vector<std::shared_ptr<const MapTile>> TileStore::tilesAround(const Eigen::Vector2d& center_m, double radius_m,
                                                                   std::vector<std::string>* errors) {
  std::vector<std::shared_ptr<const MapTile>> tiles;
  for (const map::TileId id : tileIdsAround(center_m, radius_m)) {
    try {
      if (auto t = tile(id)) tiles.push_back(std::move(t));
    } catch (const std::exception& e) {
      if (errors != nullptr) errors->push_back(e.what());
    }
  }
  return tiles;
}

TileStoreStats TileStore::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  TileStoreStats s = stats_;
  s.tiles_loaded = loaded_.size();
  return s;
}

}  // namespace rivermap::map_store
