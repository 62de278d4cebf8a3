#pragma once
// Runs the odometry over a recorded pass: conventional SLAM (GNSS only for the start pose) or GNSS/SLAM
// (every sweep bracketed by RTK FIX epochs is seeded by the antenna through the lever arm), then the
// offline trajectories (paper method, least squares) and the online seamless estimate over its result.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "client/odometry/lidar_odometry.hpp"
#include "client/pipeline/pass_water_level.hpp"
#include "client/positioning/fix_gate.hpp"
#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "client/positioning/pose_track.hpp"
#include "shared/core/trajectory.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::pipeline {

enum class Mode { kConventional, kGnssSlam };

struct PassOdometryConfig {
  Mode mode = Mode::kGnssSlam;
  std::string lidar = "vlp32c";
  odometry::OdometryConfig odometry;
  bool level_prior = true;           ///< water level (below) + the LiDAR's mounting height
  /// The level prior takes the gauge's water level (the manifest's, or `gauge_water_level_m`), checked against
  /// the level measured from the pass's first FIX sweeps and replaced by it when they disagree by more than
  /// registration::kGaugeAgreement_m (pass_water_level.hpp); false: the gauge unchecked.
  bool measure_water_level = true;
  std::optional<double> gauge_water_level_m;  ///< replaces the manifest's value (e.g. to try a wrong gauge)
  /// GNSS/SLAM: fraction of the gap between the matched and the FIX-derived position closed at each sweep
  /// (0.3 at 10 Hz: a time constant of ~0.3 s). The sweep enters the local map at the blended pose, so the
  /// map stays georeferenced instead of carrying the odometry's drift into the open sky.
  double gnss_blend = 0.3;
  /// GNSS/SLAM without FIX but with RTK FLOAT: a match farther from the FLOAT position than float_guard_m,
  /// float_guard_sigmas FLOAT sigmas and float_guard_drift of the distance since the last FIX (the
  /// odometry's honest drift, 0.4-0.7 % under the expressway) has slipped: along a monotonous bank the
  /// odometry can run metres away in seconds. The sweep is matched again from the FLOAT position. 0: off.
  double float_guard_m = 1.5;
  double float_guard_sigmas = 4.0;
  double float_guard_drift = 0.015;
  /// GNSS/SLAM: when FIX comes back after a gap, the odom frame is moved onto it instead of the sweeps.
  positioning::ReanchorSettings reanchor;
  /// GNSS/SLAM: a FIX that jumps against the motion model is refused until it is back (a wrong fix).
  positioning::FixGateSettings fix_gate;
  /// How a sweep takes its FIX and FLOAT positions: between the epochs around it (offline, the whole log is
  /// there), or on board from the epochs received so far (OnlineLocalizer sets max_extrapolation_s).
  positioning::SeedSettings seed;
  std::size_t first_frame = 0, max_frames = 0;  ///< 0: to the end
  /// Conventional mode only: leave the GNSS log out altogether (a local frame at the first sweep, the motion
  /// found by the scans), as for a capture without a receiver.
  bool ignore_gnss = false;
};

struct FrameLog {
  double stamp_s = 0.0;
  bool seeded_by_gnss = false;
  bool float_guarded = false;  ///< matched again from the FLOAT position (the first match had slipped)
  bool fix_refused = false;    ///< a FIX was there but the wrong-FIX gate refused it (positioning/fix_gate)
  odometry::FrameEstimate estimate;
};

struct PassOdometryResult {
  Trajectory trajectory;                     ///< T_map_lidar per sweep (GNSS/SLAM: blended with FIX, re-anchored)
  /// The same poses in the odom frame, which moves against the map only where GNSS returns after a gap: FIX
  /// seeds between gaps, the scan matching alone across them, and none of the re-anchoring jumps. What the
  /// offline trajectories take as odometry.
  Trajectory odom;
  std::vector<FrameLog> frames;
  std::vector<positioning::GnssObservation> gnss;
  positioning::Extrinsics extrinsics;
  double total_ms = 0.0;                     ///< preprocessing + matching + map, summed over sweeps
  bool local_frame = false;                  ///< no GNSS start: poses are relative to the first sweep
  PassWaterLevel water_level;                ///< the level the odometry used, and the one measured over the run
};

/// The pass's GNSS observations (map frame) and the antenna / LiDAR extrinsics, as runPassOdometry reads them.
/// Throws InputError for an unknown LiDAR or an unreadable GNSS log.
void loadPassGnss(const dataset::PassDataset& pass, const std::string& lidar, PassOdometryResult& result);
/// The same from the manifest alone, for a pass whose sweeps are gone (redoing the adjustments).
void loadPassGnss(const dataset::PassManifest& manifest, const std::filesystem::path& folder, const std::string& lidar,
                  PassOdometryResult& result);

/// Throws InputError when the pass has no usable start (no FIX baseline) or unreadable frames.
PassOdometryResult runPassOdometry(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                                   const std::function<void(std::size_t done, std::size_t total)>& progress = {});

/// One GNSS/SLAM sweep in the odom frame (conventional mode: the scan matching alone), shared by the pass
/// pipeline and the online localizer: seeds the match with the FIX when two epochs bracket the sweep and the
/// wrong-FIX gate accepts it, blends it towards the FIX, and re-anchors the odom frame after a gap. Writes
/// the log and the decided odom pose (which the caller adds to the map); returns the new T_map_odom when it
/// moves.
std::optional<Eigen::Isometry3d> gnssSlamSweep(odometry::LidarOdometry& odometry,
                                               positioning::GnssReanchoring& reanchoring, positioning::FixGate& fix_gate,
                                               const std::vector<positioning::GnssObservation>& gnss,
                                               const positioning::Extrinsics& extrinsics, const PassOdometryConfig& config,
                                               const io::LidarCloud& cloud, double stamp_s,
                                               const std::optional<Eigen::Isometry3d>& previous_odom,
                                               const Eigen::Isometry3d& T_map_odom, FrameLog& log,
                                               Eigen::Isometry3d& decided_odom);

/// The odometry result as the positioning library wants it (the map frame doubles as the odom frame).
positioning::OdometryTrajectory asOdometry(const Trajectory& trajectory);

}  // namespace rivermap::pipeline
