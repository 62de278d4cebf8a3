#include "server/map_store/tile_point_index.hpp"

#include "server/map_store/binary_codec.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace rivermap::map_store {

namespace {

constexpr std::uint64_t kEmptyKey = ~std::uint64_t{0};

std::uint64_t mix(std::uint64_t x) {  // murmur3 finalizer: voxel keys are far from uniformly distributed
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

std::uint64_t keyOf(const Eigen::Vector3f& p, double inverse_size) {
  return packVoxelKey(static_cast<std::int64_t>(std::floor(p.x() * inverse_size)),
                      static_cast<std::int64_t>(std::floor(p.y() * inverse_size)),
                      static_cast<std::int64_t>(std::floor(p.z() * inverse_size)));
}

// Points sorted by voxel key with an open-addressing table key -> [begin, end) of the sorted order;
// the build-time neighbourhood search over all of a tile's points.
struct SortedGrid {
  double inverse_size = 1.0;
  std::vector<std::uint32_t> order;  ///< point indices sorted by key
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> begin, end;
  std::size_t mask = 0;

  SortedGrid(const std::vector<Eigen::Vector3f>& points, double size_m) : inverse_size(1.0 / size_m) {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) keyed[i] = {keyOf(points[i], inverse_size), static_cast<std::uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    std::size_t table = 16;
    while (table < 2 * keyed.size()) table <<= 1;
    keys.assign(table, kEmptyKey);
    begin.assign(table, 0);
    end.assign(table, 0);
    mask = table - 1;
    order.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      order[i] = keyed[i].second;
      std::size_t slot = mix(keyed[i].first) & mask;
      while (keys[slot] != kEmptyKey && keys[slot] != keyed[i].first) slot = (slot + 1) & mask;
      if (keys[slot] == kEmptyKey) keys[slot] = keyed[i].first, begin[slot] = static_cast<std::uint32_t>(i);
      end[slot] = static_cast<std::uint32_t>(i + 1);
    }
  }
  template <typename F>
  void forCell(std::uint64_t key, F&& f) const {
    std::size_t slot = mix(key) & mask;
    while (keys[slot] != kEmptyKey) {
      if (keys[slot] == key) {
        for (std::uint32_t i = begin[slot]; i < end[slot]; ++i) f(order[i]);
        return;
      }
      slot = (slot + 1) & mask;
    }
  }
};

// Plane normal of the points within `radius` of `center`: the smallest eigenvector of their covariance,
// when they are thin along it and spread in two directions (a single scan line or a rail gives no plane).
Eigen::Vector3f normalAt(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& points, const SortedGrid& grid,
                         double radius, int min_neighbors, double max_thickness_m, double min_spread_m) {
  const double r2 = radius * radius;
  const auto cell = [&](float v) { return static_cast<std::int64_t>(std::floor(v * grid.inverse_size)); };
  const std::int64_t cx = cell(center.x()), cy = cell(center.y()), cz = cell(center.z());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  int n = 0;
  const Eigen::Vector3d c = center.cast<double>();
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        grid.forCell(packVoxelKey(cx + dx, cy + dy, cz + dz), [&](std::uint32_t i) {
          const Eigen::Vector3d d = points[i].cast<double>() - c;  // relative: float32 map coordinates lose precision
          if (d.squaredNorm() > r2) return;
          sum += d;
          outer += d * d.transpose();
          ++n;
        });
  if (n < min_neighbors) return Eigen::Vector3f::Zero();
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d covariance = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d values = solver.eigenvalues();  // ascending
  // Thin (map walls are a few cm thick: range noise over several sweeps) and spread in a second direction.
  const bool planar = values(1) >= min_spread_m * min_spread_m && values(0) <= max_thickness_m * max_thickness_m &&
                      values(0) <= 0.25 * values(1);
  return planar ? Eigen::Vector3f(solver.eigenvectors().col(0).cast<float>()) : Eigen::Vector3f::Zero();
}

}  // namespace

std::uint64_t packVoxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  const auto axis = [](std::int64_t v) { return static_cast<std::uint64_t>(v + (std::int64_t{1} << 20)) & 0x1FFFFFu; };
  return axis(ix) | (axis(iy) << 21) | (axis(iz) << 42);
}

TilePointIndex::TilePointIndex(const std::vector<Eigen::Vector3f>& points_map, const PointIndexConfig& config)
    : voxel_size_m_(config.voxel_size_m), octants_(config.octants) {
  // 1. A normal per point from its full-density neighbourhood.
  const SortedGrid neighborhood(points_map, config.normal_radius_m);
  std::vector<Eigen::Vector3f> normals(points_map.size());
  for (std::size_t i = 0; i < points_map.size(); ++i)
    normals[i] = normalAt(points_map[i], points_map, neighborhood, config.normal_radius_m, config.min_normal_neighbors,
                          config.max_thickness_m, config.min_spread_m);
  // 2. Planar points thinned to one per spacing sub-cell (point-to-plane does not need more); points without
  //    a plane (ladders, pipes, edges) all kept: point-to-point residuals need the full density.
  const SortedGrid spacing(points_map, config.point_spacing_m);
  std::vector<Eigen::Vector3f> kept, kept_normals;
  for (std::size_t slot = 0; slot < spacing.keys.size(); ++slot) {
    if (spacing.keys[slot] == kEmptyKey) continue;
    bool planar_kept = false;
    for (std::uint32_t j = spacing.begin[slot]; j < spacing.end[slot]; ++j) {
      const std::uint32_t i = spacing.order[j];
      const bool planar = !normals[i].isZero();
      if (planar && planar_kept) continue;
      planar_kept = planar_kept || planar;
      kept.push_back(points_map[i]);
      kept_normals.push_back(normals[i]);
    }
  }
  // 3. Group by search voxel and, inside each, by sub-cell.
  groupByVoxel(kept, kept_normals);
}

// The voxels of `kept` in a column-compressed grid over the tile's voxel rectangle (per column the z range
// it occupies; a query reads one cell, no hash), each voxel's points contiguous and ordered by octant.
void TilePointIndex::groupByVoxel(const std::vector<Eigen::Vector3f>& kept, const std::vector<Eigen::Vector3f>& kept_normals) {
  if (kept.empty()) return;
  const double inverse = 1.0 / voxel_size_m_;
  const auto voxelOf = [&](const Eigen::Vector3f& p, int a) { return static_cast<std::int64_t>(std::floor(p(a) * inverse)); };
  std::int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = voxelOf(kept.front(), a);
  for (const auto& p : kept)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], voxelOf(p, a)), hi[a] = std::max(hi[a], voxelOf(p, a));
  origin_x_ = lo[0], origin_y_ = lo[1], columns_x_ = hi[0] - lo[0] + 1, columns_y_ = hi[1] - lo[1] + 1;
  const auto columnOf = [&](const Eigen::Vector3f& p) {
    return static_cast<std::size_t>((voxelOf(p, 1) - origin_y_) * columns_x_ + (voxelOf(p, 0) - origin_x_));
  };
  // Each column's z range, then the cells of all columns back to back.
  std::vector<std::int64_t> z_lo(static_cast<std::size_t>(columns_x_ * columns_y_), std::numeric_limits<std::int64_t>::max());
  std::vector<std::int64_t> z_hi(z_lo.size(), std::numeric_limits<std::int64_t>::min());
  for (const auto& p : kept) {
    const std::size_t c = columnOf(p);
    z_lo[c] = std::min(z_lo[c], voxelOf(p, 2)), z_hi[c] = std::max(z_hi[c], voxelOf(p, 2));
  }
  columns_.assign(z_lo.size(), Column{});
  std::size_t cells = 0;
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    if (z_hi[c] < z_lo[c]) continue;
    columns_[c] = Column{static_cast<std::int32_t>(z_lo[c]), static_cast<std::uint32_t>(z_hi[c] - z_lo[c] + 1), static_cast<std::uint32_t>(cells)};
    cells += columns_[c].depth;
  }
  if (cells >= (std::size_t{1} << 28)) throw std::length_error("tile point index: the tile spans too many voxels (" + std::to_string(cells) + ")");
  // Points by (cell, octant): one sort of packed keys.
  std::vector<std::uint64_t> order(kept.size());  // (cell * 8 + octant) << 32 | point
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Vector3f& p = kept[i];
    const Column& column = columns_[columnOf(p)];
    const std::size_t cell = column.first_cell + static_cast<std::size_t>(voxelOf(p, 2) - column.z0);
    int octant = 0;
    for (int a = 0; a < 3 && octants_; ++a)  // the half-voxel index's parity: the upper half on this axis
      octant |= static_cast<int>(static_cast<std::int64_t>(std::floor(2.0 * (p(a) * inverse))) & 1) << a;
    order[i] = (static_cast<std::uint64_t>(cell * 8 + static_cast<std::size_t>(octant)) << 32) | i;
  }
  std::sort(order.begin(), order.end());
  cells_.assign(cells, Cell{});
  points_.clear(), normals_.clear();
  points_.reserve(kept.size()), normals_.reserve(kept.size());
  for (std::size_t k = 0; k < order.size();) {
    const std::size_t cell_index = static_cast<std::size_t>(order[k] >> 35);
    Cell& cell = cells_[cell_index];
    cell.first_point = static_cast<std::uint32_t>(points_.size());
    for (std::size_t octant = 0; octant < 8; ++octant) {
      for (; k < order.size() && (order[k] >> 32) == cell_index * 8 + octant; ++k) {
        const std::size_t i = order[k] & 0xFFFFFFFFu;
        points_.push_back(kept[i]);
        normals_.push_back(kept_normals[i]);
        planar_ += kept_normals[i].isZero() ? 0 : 1;
      }
      const std::size_t end = points_.size() - cell.first_point;
      if (end > 0xFFFF) throw std::length_error("tile point index: a voxel holds more than 65535 points");
      cell.octant_end[octant] = static_cast<std::uint16_t>(end);
    }
    ++voxel_count_;
  }
}

bool TilePointIndex::nearestInVoxel(const Eigen::Vector3f& q, const std::int64_t voxel[3], float& best_d2,
                                    registration::MapNeighbor& neighbor) const {
  const std::int64_t cx = voxel[0] - origin_x_, cy = voxel[1] - origin_y_;
  if (cx < 0 || cy < 0 || cx >= columns_x_ || cy >= columns_y_) return false;
  const Column& column = columns_[static_cast<std::size_t>(cy * columns_x_ + cx)];
  const std::int64_t cz = voxel[2] - column.z0;
  if (cz < 0 || cz >= static_cast<std::int64_t>(column.depth)) return false;
  const Cell& cell = cells_[column.first_cell + static_cast<std::size_t>(cz)];
  if (cell.octant_end[7] == 0) return false;
  // Per axis: the query's half of the voxel, and the squared distance to the other half (a lower bound of
  // any point there, less a margin for rounding at the middle plane).
  int own = 0;
  float across2[3] = {0.0f, 0.0f, 0.0f};
  for (int a = 0; a < 3 && octants_; ++a) {
    const double offset = static_cast<double>(q(a)) - (static_cast<double>(voxel[a]) + 0.5) * voxel_size_m_;
    own |= (offset >= 0.0 ? 1 : 0) << a;
    const double gap = std::max(0.0, std::abs(offset) - 1e-4);
    across2[a] = static_cast<float>(gap * gap);
  }
  const Eigen::Vector3f* points = points_.data() + cell.first_point;
  std::int64_t found = -1;
  // Own octant first, then those across one, two and three middle planes.
  static constexpr int kAcross[8] = {0, 1, 2, 4, 3, 5, 6, 7};
  for (const int across : kAcross) {
    const float bound = ((across & 1) ? across2[0] : 0.0f) + ((across & 2) ? across2[1] : 0.0f) + ((across & 4) ? across2[2] : 0.0f);
    if (bound >= best_d2) continue;
    const int octant = own ^ across;
    float best = best_d2;
    for (std::uint32_t i = octant ? cell.octant_end[octant - 1] : 0, end = cell.octant_end[octant]; i < end; ++i) {
      const float d2 = (points[i] - q).squaredNorm();
      if (d2 < best) best = d2, found = i;
    }
    best_d2 = best;
  }
  if (found < 0) return false;
  const std::size_t index = cell.first_point + static_cast<std::size_t>(found);
  neighbor.point = points_[index].cast<double>();
  neighbor.normal = normals_[index].cast<double>();
  return true;
}

void TilePointIndex::write(BinaryWriter& out) const {
  out.put(voxel_size_m_);
  out.put<std::uint8_t>(octants_ ? 1 : 0);
  out.put(origin_x_), out.put(origin_y_), out.put(columns_x_), out.put(columns_y_);
  out.put<std::uint64_t>(voxel_count_), out.put<std::uint64_t>(planar_);
  out.putVector(columns_);
  out.putVector(cells_);
  out.putVector(points_);
  out.putVector(normals_);
}

TilePointIndex TilePointIndex::read(BinaryReader& in) {
  constexpr std::uint64_t kMaxElements = std::uint64_t{1} << 28;
  TilePointIndex index;
  index.voxel_size_m_ = in.get<double>("points.voxel_size_m");
  if (!(index.voxel_size_m_ > 0.0) || !std::isfinite(index.voxel_size_m_)) in.fail("points.voxel_size_m", "is not a positive size");
  index.octants_ = in.get<std::uint8_t>("points.octants") != 0;
  index.origin_x_ = in.get<std::int64_t>("points.origin_x");
  index.origin_y_ = in.get<std::int64_t>("points.origin_y");
  index.columns_x_ = in.get<std::int64_t>("points.columns_x");
  index.columns_y_ = in.get<std::int64_t>("points.columns_y");
  index.voxel_count_ = in.get<std::uint64_t>("points.voxels");
  index.planar_ = in.get<std::uint64_t>("points.planar");
  index.columns_ = in.getVector<Column>("points.columns", kMaxElements);
  index.cells_ = in.getVector<Cell>("points.cells", kMaxElements);
  index.points_ = in.getVector<Eigen::Vector3f>("points.points", kMaxElements);
  index.normals_ = in.getVector<Eigen::Vector3f>("points.normals", kMaxElements);
  constexpr std::int64_t kMaxVoxelIndex = std::int64_t{1} << 30;  // 1e9 voxels from the map origin: no overflow in lookups
  if (std::abs(index.origin_x_) > kMaxVoxelIndex || std::abs(index.origin_y_) > kMaxVoxelIndex)
    in.fail("points.origin_x", "or origin_y is out of range");
  if (index.columns_x_ < 0 || index.columns_y_ < 0 || index.columns_x_ > (1 << 21) || index.columns_y_ > (1 << 21) ||
      static_cast<std::uint64_t>(index.columns_x_ * index.columns_y_) != index.columns_.size())
    in.fail("points.columns", "does not match columns_x x columns_y");
  for (const Column& column : index.columns_)
    if (std::uint64_t{column.first_cell} + column.depth > index.cells_.size()) in.fail("points.columns", "points past the cells");
  for (const Cell& cell : index.cells_) {
    for (int o = 1; o < 8; ++o)
      if (cell.octant_end[o] < cell.octant_end[o - 1]) in.fail("points.cells", "has octant ends out of order");
    if (std::uint64_t{cell.first_point} + cell.octant_end[7] > index.points_.size()) in.fail("points.cells", "points past the points");
  }
  if (index.normals_.size() != index.points_.size()) in.fail("points.normals", "differ in count from the points");
  for (const auto& p : index.points_)
    if (!p.allFinite()) in.fail("points.points", "holds a NaN or infinite coordinate");
  return index;
}

std::size_t TilePointIndex::memoryBytes() const {
  return columns_.capacity() * sizeof(Column) + cells_.capacity() * sizeof(Cell) +
         (points_.capacity() + normals_.capacity()) * sizeof(Eigen::Vector3f);
}

}  // namespace rivermap::map_store
