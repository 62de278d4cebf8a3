#pragma once
// Voxel addressing of the change evidence: integer voxel indices floor(p / voxel) packed into one 64-bit key
// (21 bits per axis: +-1 048 576 voxels, +-524 km at 0.5 m), and the voxels a ray crosses.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>

namespace rivermap::map_update {

using VoxelKey = std::uint64_t;

constexpr std::int32_t kVoxelIndexLimit = 1 << 20;

inline VoxelKey packVoxel(const Eigen::Vector3i& v) {
  const auto field = [](std::int32_t i) { return static_cast<std::uint64_t>(i + kVoxelIndexLimit) & 0x1FFFFFu; };
  return field(v.x()) | field(v.y()) << 21 | field(v.z()) << 42;
}

inline Eigen::Vector3i unpackVoxel(VoxelKey key) {
  const auto index = [](std::uint64_t field) { return static_cast<std::int32_t>(field & 0x1FFFFFu) - kVoxelIndexLimit; };
  return {index(key), index(key >> 21), index(key >> 42)};
}

/// The voxel holding p; false when p is not finite or beyond the keys' range.
inline bool voxelOf(const Eigen::Vector3d& p_m, double voxel_m, Eigen::Vector3i& out) {
  for (int axis = 0; axis < 3; ++axis) {
    const double index = std::floor(p_m[axis] / voxel_m);
    if (!(std::abs(index) < kVoxelIndexLimit - 1)) return false;
    out[axis] = static_cast<std::int32_t>(index);
  }
  return true;
}

inline Eigen::Vector3d voxelCenter(const Eigen::Vector3i& v, double voxel_m) { return (v.cast<double>().array() + 0.5) * voxel_m; }

/// Calls visit(voxel) for every voxel the segment from `from` to `to` passes through, in order, starting with
/// from's voxel and ending before to's (a 3-D digital differential analyser, Amanatides and Woo 1987). Both
/// points must lie within the keys' range.
template <typename Visit>
void forEachVoxelBefore(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double voxel_m, Visit&& visit) {
  Eigen::Vector3i v, end;
  if (!voxelOf(from, voxel_m, v) || !voxelOf(to, voxel_m, end)) return;
  const Eigen::Vector3d d = to - from;
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int axis = 0; axis < 3; ++axis) {
    step[axis] = d[axis] > 0 ? 1 : (d[axis] < 0 ? -1 : 0);
    if (step[axis] == 0) {
      t_max[axis] = t_delta[axis] = INFINITY;
      continue;
    }
    const double boundary = (v[axis] + (step[axis] > 0 ? 1 : 0)) * voxel_m;
    t_max[axis] = (boundary - from[axis]) / d[axis];
    t_delta[axis] = voxel_m / std::abs(d[axis]);
  }
  // Each step crosses one face, so the voxels from `from` to `to` are at most the L1 distance of their indices.
  const int steps = (end - v).cwiseAbs().sum();
  for (int i = 0; i < steps; ++i) {
    visit(v);
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    v[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
}

}  // namespace rivermap::map_update
