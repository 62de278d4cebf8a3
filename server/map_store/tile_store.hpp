#pragma once
// The server's view of a map folder: tiles are loaded on demand around a position, verified against their
// SHA-256 in map.json, their search structures (MapTile) read from the map (tile_search_file) or, when it
// has none for these settings, built once, and kept within a memory budget, least
// recently used out. Readers on many threads share tiles through shared_ptr: an evicted tile stays alive
// for the readers still holding it, and a tile two readers want at once is loaded once. reload() takes the
// folder's next version (a map update) while readers go on: tiles whose version and files are unchanged stay
// loaded as they are, the others are read anew when next asked for.
#include <Eigen/Core>
#include <chrono>
#include <filesystem>
#include <future>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/map_store/map_tile.hpp"
#include "shared/map/map_folder.hpp"

namespace rivermap::map_store {

struct TileStoreConfig {
  std::size_t memory_budget_bytes = std::size_t{1} << 30;  ///< search structures of loaded tiles [bytes]
  bool verify_checksums = true;                             ///< SHA-256 of every tile file on load
  MapTileConfig tile;                                       ///< how each tile's search structures are built
};

struct TileStoreStats {
  std::size_t tiles_in_map = 0, tiles_loaded = 0, memory_bytes = 0;
  std::size_t loads = 0, hits = 0, evictions = 0, failures = 0;
  double load_ms_total = 0.0;  ///< read + verify + build, summed over loads
  /// How the loads got their search structures: read from the map's stored ones or built from the points;
  /// search_stale counts the builds of those whose stored ones were made with other settings.
  std::size_t search_read = 0, search_built = 0, search_stale = 0;
};

class TileStore {
 public:
  /// Reads map.json (throws InputError naming the file and field).
  TileStore(std::filesystem::path map_folder, TileStoreConfig config);

  /// The map.json in use: a snapshot that stays valid (and unchanged) across a reload.
  std::shared_ptr<const map::MapManifest> manifest() const;
  const MapTileGeometry& geometry() const { return geometry_; }
  const std::filesystem::path& folder() const { return folder_; }

  /// The tile, loading it if needed; nullptr when the map has no such tile. Throws InputError naming the
  /// file when the tile is corrupt (checksum, size or format).
  std::shared_ptr<const MapTile> tile(map::TileId id);

  /// Every tile of the map whose square meets the disc around `center_m` (map x, y). Tiles that fail to
  /// load are left out and their errors appended to `errors` (a corrupt tile does not take its
  /// neighbours down with it).
  std::vector<std::shared_ptr<const MapTile>> tilesAround(const Eigen::Vector2d& center_m, double radius_m,
                                                          std::vector<std::string>* errors = nullptr);
  /// Appends the tiles whose square meets the box [min_m, max_m] (map x, y); a corrupt tile throws InputError.
  void tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m, std::vector<std::shared_ptr<const MapTile>>& out);
  /// The map's tile ids that meet the disc (whether loaded or not).
  std::vector<map::TileId> tileIdsAround(const Eigen::Vector2d& center_m, double radius_m) const;

  TileStoreStats stats() const;

  /// Reads map.json again (InputError naming the file and field; the store then stays on its version). Tiles
  /// whose version and checksums are the same stay loaded; changed and removed ones are dropped. Geometry
  /// (tile size, voxel, band) must be unchanged: std::invalid_argument otherwise. Returns the tiles dropped.
  std::size_t reload();

 private:
  struct Entry {
    std::shared_future<std::shared_ptr<const MapTile>> tile;
    std::size_t bytes = 0;
    std::list<map::TileId>::iterator lru;  ///< position in lru_ (front = most recent)
    std::uint64_t load_id = 0;             ///< which load filled it (a reload may drop a slot mid-load)
    std::string pcd_sha256;                ///< of the version it was loaded from
    long long version = 0;
  };
  void dropSlot(std::map<map::TileId, Entry>::iterator slot);  // with mutex_ held
  std::shared_ptr<const MapTile> load(const map::TileEntry& entry);
  void evictOverBudget();  // with mutex_ held

  std::filesystem::path folder_;
  TileStoreConfig config_;
  MapTileGeometry geometry_;

  mutable std::mutex mutex_;
  std::shared_ptr<const map::MapManifest> manifest_;
  std::map<map::TileId, Entry> loaded_;
  std::list<map::TileId> lru_;
  std::uint64_t loads_begun_ = 0;
  TileStoreStats stats_;
};

}  // namespace rivermap::map_store
