#include "server/relocalization/tile_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rivermap::relocalization {

namespace {
static_assert((std::int64_t{-5} >> 1) == -3, "arithmetic right shift (floor division by 2^k) is assumed");

std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }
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
  const double ratio = tile_size_m_ / voxel_size_m_;
  voxels_per_tile_ = std::abs(ratio - std::round(ratio)) < 1e-9 && ratio >= 1.0 ? static_cast<std::int64_t>(std::round(ratio)) : 0;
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
  // The 2x2x2 voxels nearest the query (as LocalMap: complete within half a voxel, the nearest point of the
  // eight beyond), those of them within the search radius, visited nearest first; the search stops at the
  // first voxel whose box is farther than the best point found.
  const double inverse = 1.0 / voxel_size_m_;
  const double radius2 = search_radius_m_ * search_radius_m_;
  std::int64_t lo[3];
  double to_upper[3], to_lower[3];  // per axis: distance from the query to voxel lo + 1 and to voxel lo
  for (int a = 0; a < 3; ++a) {
    const double u = query(a) * inverse;
    auto cell = static_cast<std::int64_t>(u);
    cell -= static_cast<double>(cell) > u ? 1 : 0;  // floor
    lo[a] = u - static_cast<double>(cell) < 0.5 ? cell - 1 : cell;
    const double middle = static_cast<double>(lo[a] + 1) * voxel_size_m_;  // the face between the two voxels
    to_upper[a] = query(a) >= middle ? 0.0 : middle - query(a);
    to_lower[a] = query(a) >= middle ? query(a) - middle : 0.0;
  }
  struct Candidate {
    float d2;
    std::int64_t x, y, z;
  } candidates[8];
  int n = 0;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = 0; dz <= 1; ++dz) {
        const double gx = dx ? to_upper[0] : to_lower[0], gy = dy ? to_upper[1] : to_lower[1], gz = dz ? to_upper[2] : to_lower[2];
        const double d2 = gx * gx + gy * gy + gz * gz;
        if (d2 >= radius2) continue;
        const Candidate c{static_cast<float>(d2), lo[0] + dx, lo[1] + dy, lo[2] + dz};
        int i = n++;
        for (; i > 0 && candidates[i - 1].d2 > c.d2; --i) candidates[i] = candidates[i - 1];  // insertion sort
        candidates[i] = c;
      }
  const Eigen::Vector3f q = query.cast<float>();
  float best_d2 = static_cast<float>(radius2);
  bool found = false;
  for (int k = 0; k < n; ++k) {
    const Candidate& c = candidates[k];
    if (c.d2 >= best_d2) break;  // this voxel and every later one lie farther than the best point
    const std::int64_t voxel[3] = {c.x, c.y, c.z};
    if (voxels_per_tile_ > 0) {  // voxels nest in tiles: one tile per voxel
      if (const auto* tile = tileAt(floorDiv(c.x, voxels_per_tile_), floorDiv(c.y, voxels_per_tile_)))
        found = tile->points().nearestInVoxel(q, voxel, best_d2, neighbor) || found;
      continue;
    }
    // Otherwise every tile whose square meets the voxel holds some of its points.
    const double x0 = static_cast<double>(c.x) * voxel_size_m_, y0 = static_cast<double>(c.y) * voxel_size_m_;
    const auto tx0 = static_cast<std::int64_t>(std::floor(x0 / tile_size_m_));
    const auto tx1 = static_cast<std::int64_t>(std::floor(std::nextafter(x0 + voxel_size_m_, x0) / tile_size_m_));
    const auto ty0 = static_cast<std::int64_t>(std::floor(y0 / tile_size_m_));
    const auto ty1 = static_cast<std::int64_t>(std::floor(std::nextafter(y0 + voxel_size_m_, y0) / tile_size_m_));
    for (std::int64_t ty = ty0; ty <= ty1; ++ty)
      for (std::int64_t tx = tx0; tx <= tx1; ++tx)
        if (const auto* tile = tileAt(tx, ty)) found = tile->points().nearestInVoxel(q, voxel, best_d2, neighbor) || found;
  }
  if (found) neighbor.distance_m = std::sqrt(static_cast<double>(best_d2));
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
