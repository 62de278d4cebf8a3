#include "server/mapping/voxel_centroids.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "shared/core/input_error.hpp"

namespace rivermap::mapping {

namespace {

constexpr int kBits = 21;
constexpr std::int64_t kOffset = std::int64_t{1} << (kBits - 1);
constexpr std::uint64_t kMask = (std::uint64_t{1} << kBits) - 1;

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}

std::int32_t unpack(std::uint64_t key, int axis) {
  return static_cast<std::int32_t>(static_cast<std::int64_t>((key >> (kBits * axis)) & kMask) - kOffset);
}

}  // namespace

VoxelCentroids::VoxelCentroids(double voxel_size_m)
    : inverse_size_m_(1.0 / voxel_size_m), slot_key_(1 << 16, 0), slot_voxel_(1 << 16, 0) {}

void VoxelCentroids::add(const Eigen::Vector3d& p_map) {
  std::uint64_t key = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double index = std::floor(p_map[axis] * inverse_size_m_);
    if (!(index >= -static_cast<double>(kOffset) && index < static_cast<double>(kOffset)))
      throw InputError("map point (" + std::to_string(p_map.x()) + ", " + std::to_string(p_map.y()) + ", " +
                       std::to_string(p_map.z()) + ") m is beyond the voxel grid (+-2^20 voxels): a broken pose?");
    key |= static_cast<std::uint64_t>(static_cast<std::int64_t>(index) + kOffset) << (kBits * axis);
  }
  key += 1;  // 0 marks an empty slot
  if (2 * (count_.size() + 1) > slot_key_.size()) grow();
  const std::size_t mask = slot_key_.size() - 1;
  std::size_t slot = mix(key) & mask;
  while (slot_key_[slot] != 0 && slot_key_[slot] != key) slot = (slot + 1) & mask;
  if (slot_key_[slot] == 0) {
    slot_key_[slot] = key;
    slot_voxel_[slot] = static_cast<std::uint32_t>(count_.size());
    key_.push_back(key);
    sum_m_.emplace_back(Eigen::Vector3d::Zero());
    count_.push_back(0);
  }
  const std::uint32_t voxel = slot_voxel_[slot];
  sum_m_[voxel] += p_map;
  ++count_[voxel];
}

void VoxelCentroids::grow() {
  slot_key_.assign(2 * slot_key_.size(), 0);
  slot_voxel_.assign(slot_key_.size(), 0);
  const std::size_t mask = slot_key_.size() - 1;
  for (std::uint32_t voxel = 0; voxel < key_.size(); ++voxel) {
    std::size_t slot = mix(key_[voxel]) & mask;
    while (slot_key_[slot] != 0) slot = (slot + 1) & mask;
    slot_key_[slot] = key_[voxel];
    slot_voxel_[slot] = voxel;
  }
}

std::size_t VoxelCentroids::sparseCount(std::uint32_t min_points) const {
  return static_cast<std::size_t>(std::count_if(count_.begin(), count_.end(), [&](std::uint32_t n) { return n < min_points; }));
}

std::int64_t VoxelCentroids::find(std::uint64_t key) const {
  const std::size_t mask = slot_key_.size() - 1;
  std::size_t slot = mix(key) & mask;
  while (slot_key_[slot] != 0 && slot_key_[slot] != key) slot = (slot + 1) & mask;
  return slot_key_[slot] == key ? static_cast<std::int64_t>(slot_voxel_[slot]) : -1;
}

std::vector<VoxelCentroid> VoxelCentroids::centroids(std::uint32_t min_points, double smoothing_radius_m) const {
  // The neighbourhood mean of every kept voxel (insertion order, so sums add up the same way every run).
  const double r2 = smoothing_radius_m * smoothing_radius_m;
  const int reach = smoothing_radius_m > 0.0 ? 1 : 0;
  std::vector<VoxelCentroid> smoothed;
  for (std::size_t voxel = 0; voxel < key_.size(); ++voxel) {
    if (count_[voxel] < min_points) continue;
    const Eigen::Vector3d own = sum_m_[voxel] / count_[voxel];
    const std::uint64_t key = key_[voxel] - 1;
    const std::int32_t ix = unpack(key, 0), iy = unpack(key, 1), iz = unpack(key, 2);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::uint64_t n = 0;
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const std::uint64_t neighbour =
              (static_cast<std::uint64_t>(ix + dx + kOffset) & kMask) | ((static_cast<std::uint64_t>(iy + dy + kOffset) & kMask) << kBits) |
              ((static_cast<std::uint64_t>(iz + dz + kOffset) & kMask) << (2 * kBits));
          const std::int64_t j = find(neighbour + 1);
          if (j < 0 || count_[static_cast<std::size_t>(j)] < min_points) continue;
          const auto jj = static_cast<std::size_t>(j);
          if ((sum_m_[jj] / count_[jj] - own).squaredNorm() > r2 && jj != voxel) continue;
          sum += sum_m_[jj];
          n += count_[jj];
        }
    const Eigen::Vector3d p = sum / static_cast<double>(n);
    const auto index = [&](double v) { return static_cast<std::int32_t>(std::floor(v * inverse_size_m_)); };
    smoothed.push_back({index(p.x()), index(p.y()), index(p.z()), p, count_[voxel]});
  }
  // One point per voxel again: points that moved into the same voxel merge (weighted by their returns).
  std::stable_sort(smoothed.begin(), smoothed.end(), [](const VoxelCentroid& a, const VoxelCentroid& b) {
    if (a.iy != b.iy) return a.iy < b.iy;
    if (a.ix != b.ix) return a.ix < b.ix;
    return a.iz < b.iz;
  });
  std::vector<VoxelCentroid> out;
  for (const auto& v : smoothed) {
    if (!out.empty() && out.back().ix == v.ix && out.back().iy == v.iy && out.back().iz == v.iz) {
      VoxelCentroid& merged = out.back();
      const double w = static_cast<double>(merged.count), wv = static_cast<double>(v.count);
      merged.centroid_m = (w * merged.centroid_m + wv * v.centroid_m) / (w + wv);
      merged.count += v.count;
      continue;
    }
    out.push_back(v);
  }
  return out;
}

}  // namespace rivermap::mapping
