#include "server/relocalization/tile_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rivermap::relocalization {

namespace {
static_assert((std::int64_t{-5} >> 1) == -3, "arithmetic right shift (floor division by 2^k) is assumed");
}  // namespace

void TileSet::clear() {
  tiles_.clear();
  table_.clear();
  table_nx_ = table_ny_ = 0;
  grid_levels_ = 0;
}

void TileSet::assign(const std::vector<std::shared_ptr<const map_store::MapTile>>& tiles) {
  clear();
  for (const auto& tile : tiles)
    if (tile) tiles_.push_back(tile);
  if (tiles_.empty()) return;
  const map_store::MapTile& first = *tiles_.front();
  tile_size_m_ = first.geometry().tile_size_m;
  voxel_size_m_ = first.points().voxelSize_m();
  std::int64_t x0 = std::numeric_limits<std::int64_t>::max(), y0 = x0, x1 = std::numeric_limits<std::int64_t>::min(), y1 = x1;
  const map_store::TileLikelihoodGrid* grid = nullptr;
  for (const auto& tile : tiles_) {
    if (tile->geometry().tile_size_m != tile_size_m_ || tile->points().voxelSize_m() != voxel_size_m_)
      throw std::invalid_argument("tile set: tile_" + std::to_string(tile->id().ix) + "_" + std::to_string(tile->id().iy) +
                                  " was built with another tile or voxel size");
    const auto& g = tile->grid();
    if (g.levels() > 0) {
      if (grid && (g.cellsPerTileLog2() != grid->cellsPerTileLog2() || g.marginCells() != grid->marginCells() ||
                   g.levels() != grid->levels()))
        throw std::invalid_argument("tile set: tiles with different coarse grid layouts");
      grid = &g;
    }
    x0 = std::min<std::int64_t>(x0, tile->id().ix), x1 = std::max<std::int64_t>(x1, tile->id().ix);
    y0 = std::min<std::int64_t>(y0, tile->id().iy), y1 = std::max<std::int64_t>(y1, tile->id().iy);
  }
  table_x0_ = x0, table_y0_ = y0, table_nx_ = x1 - x0 + 1, table_ny_ = y1 - y0 + 1;
  table_.assign(static_cast<std::size_t>(table_nx_ * table_ny_), nullptr);
  for (const auto& tile : tiles_)
    table_[static_cast<std::size_t>((tile->id().iy - y0) * table_nx_ + (tile->id().ix - x0))] = tile.get();
  if (grid) {
    grid_levels_ = grid->levels();
    grid_k_ = grid->cellsPerTileLog2();
    grid_margin_ = grid->marginCells();
    grid_resolution_m_ = grid->resolution_m();
  }
}

bool TileSet::nearest(const Eigen::Vector3d& query, registration::MapNeighbor& neighbor) const {
  if (tiles_.empty()) return false;
  // The 2x2x2 voxels nearest the query (as LocalMap): complete within half a voxel.
  const double inverse = 1.0 / voxel_size_m_;
  std::int64_t lo[3];
  for (int a = 0; a < 3; ++a) {
    const double u = query(a) * inverse;
    const auto cell = static_cast<std::int64_t>(std::floor(u));
    lo[a] = u - static_cast<double>(cell) < 0.5 ? cell - 1 : cell;
  }
  std::uint64_t keys[8];
  int n = 0;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = 0; dz <= 1; ++dz) keys[n++] = map_store::packVoxelKey(lo[0] + dx, lo[1] + dy, lo[2] + dz);
  // Every tile whose square meets the voxels' footprint holds some of their points.
  const double x_lo = static_cast<double>(lo[0]) * voxel_size_m_, x_hi = static_cast<double>(lo[0] + 2) * voxel_size_m_;
  const double y_lo = static_cast<double>(lo[1]) * voxel_size_m_, y_hi = static_cast<double>(lo[1] + 2) * voxel_size_m_;
  const auto tx0 = static_cast<std::int64_t>(std::floor(x_lo / tile_size_m_));
  const auto tx1 = static_cast<std::int64_t>(std::floor(std::nextafter(x_hi, x_lo) / tile_size_m_));
  const auto ty0 = static_cast<std::int64_t>(std::floor(y_lo / tile_size_m_));
  const auto ty1 = static_cast<std::int64_t>(std::floor(std::nextafter(y_hi, y_lo) / tile_size_m_));
  double best_d2 = std::numeric_limits<double>::infinity();
  bool found = false;
  for (std::int64_t ty = ty0; ty <= ty1; ++ty)
    for (std::int64_t tx = tx0; tx <= tx1; ++tx)
      if (const auto* tile = tileAt(tx, ty)) found = tile->points().nearestAmong(query, keys, 8, best_d2, neighbor) || found;
  if (found) neighbor.distance_m = std::sqrt(best_d2);
  return found;
}

std::uint8_t TileSet::likelihood(int level, std::int64_t cx, std::int64_t cy) const {
  // Tiles whose data (own cells plus the margin) meet the window [c, c + 2^level).
  const std::int64_t m = grid_margin_, w = std::int64_t{1} << level;
  const std::int64_t tx0 = (cx - m) >> grid_k_, tx1 = (cx + w - 1 + m) >> grid_k_;
  const std::int64_t ty0 = (cy - m) >> grid_k_, ty1 = (cy + w - 1 + m) >> grid_k_;
  std::uint8_t value = 0;
  for (std::int64_t ty = ty0; ty <= ty1; ++ty)
    for (std::int64_t tx = tx0; tx <= tx1; ++tx) {
      const auto* tile = tileAt(tx, ty);
      if (tile && tile->grid().levels() > 0) value = std::max(value, tile->grid().at(level, cx, cy));
    }
  return value;
}

std::int64_t TileSet::score(int level, const std::vector<GridCell>& cells, std::int64_t ox, std::int64_t oy) const {
  const std::int64_t m = grid_margin_, reach = (std::int64_t{1} << level) - 1 + m;
  std::int64_t sum = 0;
  for (const GridCell& c : cells) {
    const std::int64_t cx = c.x + ox, cy = c.y + oy;
    const std::int64_t tx0 = (cx - m) >> grid_k_, ty0 = (cy - m) >> grid_k_;
    if (tx0 == ((cx + reach) >> grid_k_) && ty0 == ((cy + reach) >> grid_k_)) {  // inside one tile: one read
      const auto* tile = tileAt(tx0, ty0);
      if (tile && tile->grid().levels() > 0) sum += tile->grid().at(level, cx, cy);
    } else {
      sum += likelihood(level, cx, cy);
    }
  }
  return sum;
}

}  // namespace rivermap::relocalization
