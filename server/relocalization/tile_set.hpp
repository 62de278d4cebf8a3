#pragma once
// The tiles around one relocalization, seen as one map: nearest point (with normal) for the ICP and the
// coarse likelihood pyramid for branch and bound, both correct across tile borders (a query asks every tile
// whose data can reach it and keeps the best answer). Holds the tiles' shared pointers for the query.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "server/map_store/map_tile.hpp"
#include "shared/registration/point_map.hpp"

namespace rivermap::relocalization {

/// A scan point's coarse grid cell (global cell indices).
struct GridCell {
  std::int64_t x = 0, y = 0;
};

class TileSet final : public registration::PointMap {
 public:
  /// Replaces the tiles (the table's memory is reused). Every tile must have the same geometry and grid
  /// layout; throws std::invalid_argument otherwise (a tile store built with mixed configurations).
  void assign(const std::vector<std::shared_ptr<const map_store::MapTile>>& tiles);
  void clear();

  /// Nearest map point within the search radius, among the 2x2x2 index voxels nearest the query (complete
  /// within half a voxel).
  bool nearest(const Eigen::Vector3d& query, registration::MapNeighbor& neighbor) const override;
  void setSearchRadius(double radius_m) { search_radius_m_ = radius_m; }
  bool empty() const override { return tiles_.empty(); }
  std::size_t tileCount() const { return tiles_.size(); }

  // Coarse grid: valid when hasGrid().
  bool hasGrid() const { return grid_levels_ > 0; }
  int gridLevels() const { return grid_levels_; }
  double gridResolution_m() const { return grid_resolution_m_; }
  /// Likelihood 0..255 of the level-`level` window starting at cell (cx, cy): the maximum over the tiles.
  std::uint8_t likelihood(int level, std::int64_t cx, std::int64_t cy) const;
  /// Sum of likelihood(level, cell + (ox, oy)) over `cells`.
  std::int64_t score(int level, const std::vector<GridCell>& cells, std::int64_t ox, std::int64_t oy) const;

 private:
  const map_store::MapTile* tileAt(std::int64_t tx, std::int64_t ty) const {
    const std::int64_t x = tx - table_x0_, y = ty - table_y0_;
    if (x < 0 || y < 0 || x >= table_nx_ || y >= table_ny_) return nullptr;
    return table_[static_cast<std::size_t>(y * table_nx_ + x)];
  }

  std::vector<std::shared_ptr<const map_store::MapTile>> tiles_;
  std::vector<const map_store::MapTile*> table_;  ///< tiles by (ix, iy) over their bounding range; null: absent
  std::int64_t table_x0_ = 0, table_y0_ = 0, table_nx_ = 0, table_ny_ = 0;
  double tile_size_m_ = 1.0, voxel_size_m_ = 1.0;
  std::int64_t voxels_per_tile_ = 0;  ///< when the tile size is a whole number of voxels (else 0)
  double search_radius_m_ = 1e9;      ///< unbounded by default
  int grid_levels_ = 0, grid_k_ = 0, grid_margin_ = 0;
  double grid_resolution_m_ = 0.0;
};

}  // namespace rivermap::relocalization
