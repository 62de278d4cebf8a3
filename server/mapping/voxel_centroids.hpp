#pragma once
// Voxel downsampling of the whole map: every return adds to the sums of its voxel, and each voxel becomes one
// point. Averaging many returns of the same surface lowers the range noise (3 cm sigma in the simulator) along
// the surface normal. The plain centroid of a voxel is biased, though: the voxel's faces cut the noise, so a
// voxel that catches the tail of a surface's returns sits 3-5 cm in front of or behind it (on the tiny survey
// with true poses: median 2.6 cm off). So each point is the mean of the returns of the neighbouring voxels
// whose centroids lie within smoothing_radius_m of its own (median 0.2 mm; corners round off by a few cm),
// and points that then share a voxel merge.
// An open-addressing hash keyed by the voxel indices; it grows by doubling, so a long build reallocates a few
// dozen times in all, never per sweep.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rivermap::mapping {

struct VoxelCentroid {
  std::int32_t ix = 0, iy = 0, iz = 0;  ///< voxel indices: floor(coordinate / voxel size)
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  std::uint32_t count = 0;  ///< returns in the voxel
};

class VoxelCentroids {
 public:
  explicit VoxelCentroids(double voxel_size_m);

  /// Throws InputError when p lies beyond the +-2^20 voxels the keys hold (+-105 km at 0.1 m): a broken pose.
  void add(const Eigen::Vector3d& p_map);
  std::size_t voxelCount() const { return count_.size(); }
  /// Voxels with fewer than min_points returns.
  std::size_t sparseCount(std::uint32_t min_points) const;
  /// The voxels with at least `min_points` returns (fewer: spikes, mixed pixels), each point the mean over its
  /// neighbourhood as above (radius 0: the plain centroid); sorted by (iy, ix, iz) of the voxel the point lies
  /// in, one point per voxel, so that the output is deterministic.
  std::vector<VoxelCentroid> centroids(std::uint32_t min_points, double smoothing_radius_m) const;

 private:
  void grow();
  /// The voxel index of a packed key, or -1.
  std::int64_t find(std::uint64_t key) const;
  double inverse_size_m_;
  std::vector<std::uint64_t> slot_key_;  ///< packed indices + 1 (0: empty)
  std::vector<std::uint32_t> slot_voxel_;
  std::vector<std::uint64_t> key_;       ///< per voxel, in insertion order
  std::vector<Eigen::Vector3d> sum_m_;
  std::vector<std::uint32_t> count_;
};

}  // namespace rivermap::mapping
