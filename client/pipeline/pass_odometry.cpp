#include "client/pipeline/pass_odometry.hpp"

#include <algorithm>

#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::pipeline {

positioning::OdometryTrajectory asOdometry(const Trajectory& trajectory) {
  positioning::OdometryTrajectory out;
  out.reserve(trajectory.size());
  for (const auto& pose : trajectory) out.push_back({pose.stamp_s, pose.T_map_frame});
  return out;
}

void loadPassGnss(const dataset::PassDataset& pass, const std::string& lidar, PassOdometryResult& result) {
  const auto& manifest = pass.manifest();
  result.extrinsics = {manifest.gnss.T_body_antenna, manifest.lidar(lidar).T_body_sensor};
  result.gnss = positioning::toObservations(nmea::readNmeaLog(pass.resolve(manifest.gnss.log)),
                                            geo::MapProjection(manifest.projection));
}

std::optional<Eigen::Isometry3d> gnssSlamSweep(odometry::LidarOdometry& odometry,
                                               positioning::GnssReanchoring& reanchoring, positioning::FixGate& fix_gate,
                                               const std::vector<positioning::GnssObservation>& gnss,
                                               const positioning::Extrinsics& extrinsics, const PassOdometryConfig& config,
                                               const io::LidarCloud& cloud, double stamp_s,
                                               const std::optional<Eigen::Isometry3d>& previous_odom,
                                               const Eigen::Isometry3d& T_map_odom, FrameLog& log,
                                               Eigen::Isometry3d& decided_odom) {
  std::optional<Eigen::Vector3d> fix_map;  // the LiDAR position from FIX
  if (config.mode == Mode::kGnssSlam && previous_odom)
    // Orientation from the last estimate (heading changes little in 0.1 s), position from the antenna.
    fix_map = positioning::lidarPositionFromFix(gnss, stamp_s, (T_map_odom * *previous_odom).linear(), extrinsics);
  log.stamp_s = stamp_s;
  if (fix_map) {
    const Eigen::Vector3d predicted_map = T_map_odom * odometry.predict(stamp_s).translation();
    const bool continuous = reanchoring.use(stamp_s) != positioning::FixUse::kReanchor;
    if (!fix_gate.accept(stamp_s, *fix_map, predicted_map, continuous)) {
      fix_map.reset();  // a wrong fix: this sweep goes on as without FIX
      log.fix_refused = true;
    }
  } else {
    fix_gate.noFix();
  }
  const positioning::FixUse use = fix_map ? reanchoring.use(stamp_s) : positioning::FixUse::kSettle;
  // Seeded: the FIX is the initial guess, which also holds the directions the sweep cannot see. While the
  // odom frame settles after a gap the matched pose is kept as it is; otherwise it is blended towards the FIX.
  std::optional<Eigen::Isometry3d> prior;  // odom frame
  if (fix_map && use != positioning::FixUse::kReanchor) {
    prior = *previous_odom;
    prior->translation() = T_map_odom.inverse() * *fix_map;
    if (use == positioning::FixUse::kSeed) reanchoring.seeded(stamp_s, prior->translation());
  }
  log.seeded_by_gnss = prior.has_value();
  log.estimate = odometry.match(cloud, stamp_s, prior);  // on the motion model unless seeded
  decided_odom = log.estimate.T_map_lidar;
  if (prior && use == positioning::FixUse::kSeed)
    decided_odom.translation() += config.gnss_blend * (prior->translation() - decided_odom.translation());
  if (!fix_map && config.mode == Mode::kGnssSlam && previous_odom && config.float_guard_m > 0.0) {
    const Eigen::Isometry3d matched_map = T_map_odom * decided_odom;
    const auto floating = positioning::lidarPositionFromFloat(gnss, stamp_s, matched_map.linear(), extrinsics);
    const double since_fix_m = (decided_odom.translation() - reanchoring.lastFixOdomPosition()).head<2>().norm();
    const double guard_m = std::max({config.float_guard_m, config.float_guard_sigmas * (floating ? floating->sigma_horizontal_m : 0.0),
                                     config.float_guard_drift * since_fix_m});
    if (floating && (matched_map.translation() - floating->p_map_lidar).head<2>().norm() > guard_m) {
      Eigen::Isometry3d from_float = *previous_odom;
      from_float.translation() = T_map_odom.inverse() * floating->p_map_lidar;
      const Eigen::Isometry3d slipped = decided_odom;
      log.estimate = odometry.match(cloud, stamp_s, from_float);
      log.float_guarded = true;
      decided_odom = log.estimate.T_map_lidar;
      // The slip happened before this sweep as well: move the motion model with the correction, or its
      // velocity would carry the jump into the next prediction.
      odometry.shiftMotionHistory(decided_odom * slipped.inverse());
    }
  }
  // The first sweep (no previous pose) has no FIX position yet but is not a gap: the start settles on.
  if (!fix_map) return previous_odom || config.mode != Mode::kGnssSlam ? reanchoring.withoutFix(T_map_odom) : std::nullopt;
  if (use == positioning::FixUse::kReanchor) return reanchoring.reanchor(stamp_s, *fix_map, decided_odom.translation(), T_map_odom);
  if (use == positioning::FixUse::kSettle) return reanchoring.settle(stamp_s, *fix_map, decided_odom.translation(), T_map_odom);
  return std::nullopt;
}

namespace {

/// Adds the sweep to the map at the decided odom pose and records it, in the map frame (through the settling
/// track's fit so far, when there is one) and in the odom frame.
void finishSweep(odometry::LidarOdometry& odometry, FrameLog& log, const Eigen::Isometry3d& decided_odom,
                 const Eigen::Isometry3d& T_map_odom_reported, PassOdometryResult& result) {
  odometry.integrate(log.stamp_s, decided_odom, &log.estimate);
  result.odom.push_back({log.stamp_s, decided_odom});
  result.total_ms += log.estimate.preprocess_ms + log.estimate.register_ms + log.estimate.map_ms;
  result.trajectory.push_back({log.stamp_s, T_map_odom_reported * decided_odom});
  result.frames.push_back(std::move(log));
}

}  // namespace

PassOdometryResult runPassOdometry(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto& manifest = pass.manifest();
  const auto& lidar = manifest.lidar(config.lidar);
  const auto& frames = pass.frames(config.lidar);
  PassOdometryResult result;
  loadPassGnss(pass, config.lidar, result);

  // Start: the first FIX baseline (both modes: conventional SLAM needs a start pose in the map too).
  // From the first sweep asked for: a run over part of a pass starts where that part starts.
  double start_stamp = 0.0;
  const double not_before_s = config.first_frame == 0            ? -1e300
                              : config.first_frame < frames.size() ? frames[config.first_frame].stamp_s
                                                                   : 1e300;
  std::optional<Eigen::Isometry3d> start =
      positioning::startPoseFromFix(result.gnss, result.extrinsics, &start_stamp, not_before_s);
  if (!start && config.mode == Mode::kGnssSlam)
    throw InputError(pass.folder().string() + ": no RTK FIX baseline to start from in the GNSS log (GNSS/SLAM needs one; "
                     "--mode conventional runs without GNSS in a local frame)");
  if (!start) {  // conventional SLAM without GNSS: the first sweep defines the (local) map frame
    start = Eigen::Isometry3d::Identity();
    start_stamp = frames.empty() ? 0.0 : frames.front().stamp_s;
    result.local_frame = true;
  }
  odometry::OdometryConfig odometry_config = config.odometry;
  odometry_config.sweep_duration_s = 1.0 / lidar.rate_hz;
  // The level prior needs the map's water height; a local frame from the first sweep has none.
  odometry_config.icp.level_prior = config.level_prior && !result.local_frame;
  odometry::levelOnWater(odometry_config, manifest.water_level_m, lidar.T_body_sensor.translation().z());
  odometry::LidarOdometry odometry(odometry_config);

  std::size_t first = config.first_frame;
  while (first < frames.size() && frames[first].stamp_s < start_stamp) ++first;
  // The motion over one sweep from the GNSS speed, so the motion model starts moving.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (first + 1 < frames.size()) {
    const auto next = positioning::lidarPositionFromFix(result.gnss, frames[first + 1].stamp_s, start->linear(), result.extrinsics);
    const auto here = positioning::lidarPositionFromFix(result.gnss, frames[first].stamp_s, start->linear(), result.extrinsics);
    if (next && here) motion.translation() = start->linear().transpose() * (*next - *here);
  }
  Eigen::Isometry3d start_pose = *start;
  if (const auto p = positioning::lidarPositionFromFix(result.gnss, frames[first].stamp_s, start->linear(), result.extrinsics))
    start_pose.translation() = *p;
  odometry.reset(start_pose, motion);

  const std::size_t end = config.max_frames ? std::min(frames.size(), first + config.max_frames) : frames.size();
  io::LidarCloud cloud;  // reused: no per-sweep allocation once grown
  // The odometry and its local map live in an odom frame; T_map_odom moves only when GNSS comes back after a
  // gap (positioning/gnss_reanchoring), so the map stays one rigid frame and the increments stay clean.
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  positioning::GnssReanchoring reanchoring(config.reanchor);
  positioning::FixGate fix_gate(config.fix_gate);
  if (first < end) reanchoring.start(frames[first].stamp_s, start_pose.translation());
  std::optional<Eigen::Isometry3d> previous;  // T_odom_lidar of the last sweep
  for (std::size_t i = first; i < end; ++i) {
    const double stamp_s = frames[i].stamp_s;
    pass.loadFrame(config.lidar, i, cloud);
    FrameLog log;
    Eigen::Isometry3d decided = Eigen::Isometry3d::Identity();
    if (const auto refit = gnssSlamSweep(odometry, reanchoring, fix_gate, result.gnss, result.extrinsics, config, cloud, stamp_s,
                                         previous, T_map_odom, log, decided))
      T_map_odom = *refit;
    finishSweep(odometry, log, decided, reanchoring.refined(T_map_odom).value_or(T_map_odom), result);
    previous = decided;
    if (progress) progress(i + 1 - first, end - first);
  }
  return result;
}

}  // namespace rivermap::pipeline
