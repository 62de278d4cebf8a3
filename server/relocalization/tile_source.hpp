#pragma once
// Where the relocalizer gets its tiles: the tile store (loads on demand, LRU) or, for programs and tests
// without one, every tile of a map held in memory (InMemoryTiles).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "server/map_store/map_tile.hpp"

namespace rivermap::relocalization {

class TileSource {
 public:
  virtual ~TileSource() = default;
  virtual const map_store::MapTileGeometry& geometry() const = 0;
  /// Appends the map's tiles whose square meets the box [min_m, max_m] (map x / y), loading them if needed;
  /// tiles the map does not have are simply absent. May throw InputError for a corrupt tile.
  virtual void tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
                       std::vector<std::shared_ptr<const map_store::MapTile>>& out) = 0;
};

}  // namespace rivermap::relocalization
