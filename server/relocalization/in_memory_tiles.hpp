#pragma once
// Every tile of a map, built once and held in memory: the tile source of the CLI, the tests and the
// benchmark until the tile store (server/map_store/tile_store) serves them on demand.
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "server/relocalization/tile_source.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::relocalization {

struct TileLoadStats {
  std::size_t tiles = 0, points = 0;
  double read_s = 0.0;    ///< checksum and PCD reading (tiles built here)
  double build_s = 0.0;   ///< MapTile construction (point index and likelihood pyramid)
  std::size_t stored = 0; ///< tiles whose search structures were read from the map (tile_search_file)
  double stored_read_s = 0.0;  ///< their read, checksum included
  std::size_t memory_bytes = 0;
};

class InMemoryTiles final : public TileSource {
 public:
  explicit InMemoryTiles(const map_store::MapTileGeometry& geometry) : geometry_(geometry) {}

  /// Every tile of a map folder whose square meets [region_min_m, region_max_m] (default: all); checksums
  /// verified (InputError naming the file on a mismatch).
  static InMemoryTiles fromMapFolder(const std::filesystem::path& map_folder, const map_store::MapTileConfig& config,
                                     TileLoadStats* stats = nullptr,
                                     const Eigen::Vector2d& region_min_m = Eigen::Vector2d::Constant(-1e300),
                                     const Eigen::Vector2d& region_max_m = Eigen::Vector2d::Constant(1e300));
  /// Cuts map points into the tiles of `geometry` and builds them (tests and benchmarks).
  static InMemoryTiles fromPoints(const std::vector<Eigen::Vector3f>& points_map, const map_store::MapTileGeometry& geometry,
                                  const map_store::MapTileConfig& config, TileLoadStats* stats = nullptr);

  void add(std::shared_ptr<const map_store::MapTile> tile);

  const map_store::MapTileGeometry& geometry() const override { return geometry_; }
  void tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
               std::vector<std::shared_ptr<const map_store::MapTile>>& out) override;

  std::size_t size() const { return tiles_.size(); }
  std::size_t memoryBytes() const;
  /// The tiles by (ix, iy).
  const std::map<std::pair<std::int32_t, std::int32_t>, std::shared_ptr<const map_store::MapTile>>& tiles() const { return tiles_; }

 private:
  map_store::MapTileGeometry geometry_;
  std::map<std::pair<std::int32_t, std::int32_t>, std::shared_ptr<const map_store::MapTile>> tiles_;  ///< by (ix, iy)
};

}  // namespace rivermap::relocalization
