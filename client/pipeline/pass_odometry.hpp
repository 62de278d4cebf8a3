#pragma once
// Runs the odometry over a recorded pass: conventional SLAM (GNSS only for the start pose) or GNSS/SLAM
// (every sweep bracketed by RTK FIX epochs is seeded by the antenna through the lever arm), then the
// offline trajectories (paper method, least squares) and the online seamless estimate over its result.
#include <functional>
#include <string>
#include <vector>

#include "client/odometry/lidar_odometry.hpp"
#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"
#include "shared/core/trajectory.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::pipeline {

enum class Mode { kConventional, kGnssSlam };

struct PassOdometryConfig {
  Mode mode = Mode::kGnssSlam;
  std::string lidar = "vlp32c";
  odometry::OdometryConfig odometry;
  bool level_prior = true;           ///< water level from the manifest + the LiDAR's mounting height
  /// GNSS/SLAM: fraction of the gap between the matched and the FIX-derived position closed at each sweep
  /// (0.3 at 10 Hz: a time constant of ~0.3 s). The sweep enters the local map at the blended pose, so the
  /// map stays georeferenced instead of carrying the odometry's drift into the open sky.
  double gnss_blend = 0.3;
  std::size_t first_frame = 0, max_frames = 0;  ///< 0: to the end
};

struct FrameLog {
  double stamp_s = 0.0;
  bool seeded_by_gnss = false;
  odometry::FrameEstimate estimate;
};

struct PassOdometryResult {
  Trajectory trajectory;                     ///< T_map_lidar per sweep (GNSS/SLAM: blended with FIX)
  Trajectory relative;                       ///< the scan matching's own increments chained (for adjustment)
  std::vector<FrameLog> frames;
  std::vector<positioning::GnssObservation> gnss;
  positioning::Extrinsics extrinsics;
  double total_ms = 0.0;                     ///< preprocessing + matching + map, summed over sweeps
  bool local_frame = false;                  ///< no GNSS start: poses are relative to the first sweep
};

/// Throws InputError when the pass has no usable start (no FIX baseline) or unreadable frames.
PassOdometryResult runPassOdometry(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                                   const std::function<void(std::size_t done, std::size_t total)>& progress = {});

/// The odometry result as the positioning library wants it (the map frame doubles as the odom frame).
positioning::OdometryTrajectory asOdometry(const Trajectory& trajectory);

}  // namespace rivermap::pipeline
