#include "server/map_store/tile_point_index.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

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
    : voxel_size_m_(config.voxel_size_m) {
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
  // 3. Group by search voxel: contiguous points per voxel, an open-addressing table over the voxels.
  const SortedGrid voxels(kept, config.voxel_size_m);
  points_.reserve(kept.size());
  normals_.reserve(kept.size());
  std::size_t table = 16;
  while (table < 2 * kept.size() / 4 + 16) table <<= 1;
  keys_.assign(table, kEmptyKey);
  begin_.assign(table, 0);
  count_.assign(table, 0);
  mask_ = table - 1;
  for (std::size_t slot = 0; slot < voxels.keys.size(); ++slot) {
    if (voxels.keys[slot] == kEmptyKey) continue;
    const std::uint64_t key = voxels.keys[slot];
    std::size_t target = mix(key) & mask_;
    while (keys_[target] != kEmptyKey) target = (target + 1) & mask_;
    keys_[target] = key;
    begin_[target] = static_cast<std::uint32_t>(points_.size());
    for (std::uint32_t i = voxels.begin[slot]; i < voxels.end[slot] && count_[target] < 0xFFFF; ++i) {
      points_.push_back(kept[voxels.order[i]]);
      normals_.push_back(kept_normals[voxels.order[i]]);
      planar_ += normals_.back().isZero() ? 0 : 1;
      ++count_[target];
    }
    ++voxel_count_;
  }
  if (4 * voxel_count_ > 3 * table) {  // keep the load factor low: grow and re-insert (rare: dense tiles)
    std::size_t bigger = table;
    while (bigger < 2 * voxel_count_) bigger <<= 1;
    std::vector<std::uint64_t> keys(bigger, kEmptyKey);
    std::vector<std::uint32_t> begins(bigger, 0);
    std::vector<std::uint16_t> counts(bigger, 0);
    for (std::size_t s = 0; s < table; ++s) {
      if (keys_[s] == kEmptyKey) continue;
      std::size_t target = mix(keys_[s]) & (bigger - 1);
      while (keys[target] != kEmptyKey) target = (target + 1) & (bigger - 1);
      keys[target] = keys_[s], begins[target] = begin_[s], counts[target] = count_[s];
    }
    keys_.swap(keys), begin_.swap(begins), count_.swap(counts);
    mask_ = bigger - 1;
  }
}

std::size_t TilePointIndex::slotOf(std::uint64_t key) const {
  std::size_t slot = mix(key) & mask_;
  while (keys_[slot] != kEmptyKey && keys_[slot] != key) slot = (slot + 1) & mask_;
  return slot;
}

bool TilePointIndex::nearestInVoxel(const Eigen::Vector3f& q, std::uint64_t key, float& best_d2,
                                    registration::MapNeighbor& neighbor) const {
  if (keys_.empty()) return false;
  const std::size_t slot = slotOf(key);
  if (keys_[slot] == kEmptyKey) return false;
  std::int64_t found = -1;
  const std::uint32_t end = begin_[slot] + count_[slot];
  for (std::uint32_t i = begin_[slot]; i < end; ++i) {
    const float d2 = (points_[i] - q).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, found = i;
  }
  if (found < 0) return false;
  neighbor.point = points_[static_cast<std::size_t>(found)].cast<double>();
  neighbor.normal = normals_[static_cast<std::size_t>(found)].cast<double>();
  return true;
}

std::size_t TilePointIndex::memoryBytes() const {
  return keys_.capacity() * sizeof(std::uint64_t) + begin_.capacity() * sizeof(std::uint32_t) +
         count_.capacity() * sizeof(std::uint16_t) + (points_.capacity() + normals_.capacity()) * sizeof(Eigen::Vector3f);
}

}  // namespace rivermap::map_store
