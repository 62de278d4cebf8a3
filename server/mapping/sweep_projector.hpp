#pragma once
// A sweep into the map frame, deskewed: each return was measured in the sensor frame at its own firing time
// (field t), so it is moved with the LiDAR pose at stamp + t, interpolated between the sweep's start and end
// poses (the trajectory's samples around it). Invalid returns (NaN, inf, zero range) and those outside the
// range limits are dropped. Buffers are kept across sweeps: a long build allocates nothing per sweep.
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "shared/io/lidar_pcd.hpp"

namespace rivermap::mapping {

struct ProjectedSweep {
  std::vector<Eigen::Vector3d> points_map;   ///< every valid return, map frame
  std::vector<Eigen::Vector3d> origins_map;  ///< the sensor origin each return was fired from, map frame
  std::vector<float> range_m;                ///< its range
  void clear() { points_map.clear(), origins_map.clear(), range_m.clear(); }
};

class SweepProjector {
 public:
  SweepProjector(double min_range_m, double max_range_m);

  /// Fills `out` (cleared first) with the valid returns of `cloud`; t is clamped to [0, sweep duration].
  void project(const io::LidarCloud& cloud, const Eigen::Isometry3d& T_map_lidar_start,
               const Eigen::Isometry3d& T_map_lidar_end, double sweep_duration_s, ProjectedSweep& out);

 private:
  // Poses at kSlices + 1 instants over the sweep; a point blends the two around its time. The blend of two
  // transformed points is off the slerped pose by the square of the rotation between slices (negligible).
  static constexpr int kSlices = 32;
  std::array<Eigen::Matrix3d, kSlices + 1> rotation_;
  std::array<Eigen::Vector3d, kSlices + 1> translation_;
  double min_range_m_, max_range_m_;
};

}  // namespace rivermap::mapping
