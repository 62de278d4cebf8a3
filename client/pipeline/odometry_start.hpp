#pragma once
// Where and how the odometry of a pass starts, for the pass pipeline and the onboard localizer alike: the
// first FIX baseline's pose (paper step 2; a local frame at the first sweep when there is none and the mode
// allows it), and the sensor's motion at that moment from what is there, never an assumed zero: the FIX track,
// else the receiver's speed over ground (RMC) and course, else unknown (the odometry then searches for it).
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "client/odometry/lidar_odometry.hpp"
#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "client/positioning/pose_track.hpp"

namespace rivermap::pipeline {

struct OdometryStart {
  std::size_t first_frame = 0;  ///< index of the first sweep the odometry runs on
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();
  bool local_frame = false;     ///< no FIX baseline: the map frame is the first sweep's sensor frame
  Eigen::Isometry3d motion_per_sweep = Eigen::Isometry3d::Identity();  ///< T_previous_current, sensor frame
  std::optional<odometry::AxisSigmas> motion_sigma;  ///< nullopt: the motion is unknown
  enum class MotionSource { kFixTrack, kSpeedOverGround, kUnknown } motion_source = MotionSource::kUnknown;
};

/// `sweep_stamps_s`: the LiDAR's sweep stamps; the start is the first FIX baseline at or after
/// `first_frame`'s stamp, or, with `not_before_s` (a boat starting now), the latest one after it. nullopt when
/// there is no FIX baseline, or no FIX at the start sweep itself, and `allow_local_frame` is false. `seed`: how
/// FIX positions are taken at the sweeps (on board: from the epochs received so far).
std::optional<OdometryStart> findOdometryStart(const std::vector<double>& sweep_stamps_s, std::size_t first_frame,
                                               const std::vector<positioning::GnssObservation>& gnss,
                                               const positioning::Extrinsics& extrinsics, bool allow_local_frame,
                                               const positioning::SeedSettings& seed = {},
                                               std::optional<double> not_before_s = std::nullopt);

}  // namespace rivermap::pipeline
