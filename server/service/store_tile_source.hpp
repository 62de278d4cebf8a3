#pragma once
// The tile store as the relocalizer's tile source: tiles are loaded on demand and shared by all workers.
#include "server/map_store/tile_store.hpp"
#include "server/relocalization/tile_source.hpp"

namespace rivermap::service {

class StoreTileSource final : public relocalization::TileSource {
 public:
  explicit StoreTileSource(map_store::TileStore& store) : store_(store) {}
  const map_store::MapTileGeometry& geometry() const override { return store_.geometry(); }
  void tilesIn(const Eigen::Vector2d& min_m, const Eigen::Vector2d& max_m,
               std::vector<std::shared_ptr<const map_store::MapTile>>& out) override {
    store_.tilesIn(min_m, max_m, out);
  }

 private:
  map_store::TileStore& store_;
};

}  // namespace rivermap::service
