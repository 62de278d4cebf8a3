#pragma once
// The paper's sampling (method step 4): drop invalid points, deskew the sweep with the motion estimate,
// keep an optional height band, take one representative point from each voxel that holds at least k points
// (which also removes spike noise), then sample uniformly so near and far points are equally represented.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "shared/io/lidar_pcd.hpp"

namespace rivermap::odometry {

struct PreprocessConfig {
  double min_range_m = 2.0;     ///< closer returns are the boat itself
  double max_range_m = 120.0;
  bool use_height_band = false;  ///< keep only band_min_m <= z <= band_max_m in the sensor frame
  double band_min_m = -0.5;      ///< paper: -0.5 m
  double band_max_m = 0.5;       ///< paper: +0.5 m
  double voxel_size_m = 0.5;     ///< sampling voxel
  int min_points_per_voxel = 2;  ///< k: voxels with fewer points (isolated spikes) are dropped
  int max_sampled_points = 1500; ///< after uniform sampling
  double map_voxel_size_m = 0.25; ///< the denser sample that goes into the local map (same k)
  bool deskew = true;
  std::uint64_t sampling_seed = 0x9E3779B97F4A7C15ull;  ///< of the uniform sampling (runs are repeatable)
};

/// Counts of what each stage kept, for the per-frame log.
struct PreprocessStats {
  std::size_t input = 0, valid = 0, in_band = 0, voxels = 0, representatives = 0, sampled = 0;
};

class ScanPreprocessor {
 public:
  explicit ScanPreprocessor(const PreprocessConfig& config);

  /// `motion_over_sweep` is T_start_end, the sensor motion during the sweep (identity: no deskew).
  /// Fills `deskewed` (all valid points, in the sensor frame at the sweep's first firing) and `sampled`.
  /// Buffers are reused across calls; an empty or all-invalid sweep gives empty outputs.
  PreprocessStats process(const io::LidarCloud& cloud, const Eigen::Isometry3d& motion_over_sweep, double sweep_duration_s,
                          std::vector<Eigen::Vector3d>& deskewed, std::vector<Eigen::Vector3d>& sampled);

  const PreprocessConfig& config() const { return config_; }
  /// The voxel representatives of the last sweep (before uniform sampling).
  const std::vector<Eigen::Vector3d>& representatives() const { return representatives_; }
  /// Representatives on the finer map voxel: what the local map stores (point matching wants density).
  const std::vector<Eigen::Vector3d>& mapPoints() const { return map_points_; }

 private:
  PreprocessConfig config_;
  // Open-addressing voxel table reused across sweeps: keys, the first point of each voxel, its count.
  std::vector<std::uint64_t> slot_key_;
  std::vector<std::int32_t> slot_point_;
  std::vector<std::int32_t> slot_count_;
  std::vector<std::uint32_t> used_slots_;
  std::size_t voxelRepresentatives(const std::vector<Eigen::Vector3d>& points, double voxel_size_m,
                                   std::vector<Eigen::Vector3d>& out);
  std::vector<Eigen::Vector3d> representatives_, map_points_;
  std::vector<std::uint32_t> order_;
  std::vector<Eigen::Vector3d> in_band_;
  std::uint64_t sample_state_;
};

}  // namespace rivermap::odometry
