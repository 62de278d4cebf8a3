#include "client/pipeline/pass_odometry.hpp"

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

PassOdometryResult runPassOdometry(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto& manifest = pass.manifest();
  const auto& lidar = manifest.lidar(config.lidar);
  const auto& frames = pass.frames(config.lidar);
  PassOdometryResult result;
  result.extrinsics = {manifest.gnss.T_body_antenna, lidar.T_body_sensor};
  result.gnss = positioning::toObservations(nmea::readNmeaLog(pass.resolve(manifest.gnss.log)),
                                            geo::MapProjection(manifest.projection));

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
  odometry_config.icp.level_height_m = manifest.water_level_m + lidar.T_body_sensor.translation().z();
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
  std::optional<Eigen::Isometry3d> previous;
  for (std::size_t i = first; i < end; ++i) {
    pass.loadFrame(config.lidar, i, cloud);
    std::optional<Eigen::Isometry3d> prior;
    if (config.mode == Mode::kGnssSlam && previous) {
      // Orientation from the last estimate (heading changes little in 0.1 s), position from the antenna.
      if (const auto p = positioning::lidarPositionFromFix(result.gnss, frames[i].stamp_s, previous->linear(), result.extrinsics)) {
        prior = *previous;
        prior->translation() = *p;
      }
    }
    FrameLog log;
    log.stamp_s = frames[i].stamp_s;
    log.seeded_by_gnss = prior.has_value();
    log.estimate = odometry.match(cloud, frames[i].stamp_s, prior);
    Eigen::Isometry3d decided = log.estimate.T_map_lidar;
    if (prior) decided.translation() += config.gnss_blend * (prior->translation() - decided.translation());
    odometry.integrate(frames[i].stamp_s, decided, &log.estimate);
    // Increments of the scan matching alone, chained: what the offline adjustment treats as odometry.
    const Eigen::Isometry3d step = previous ? Eigen::Isometry3d(previous->inverse() * log.estimate.T_map_lidar)
                                            : Eigen::Isometry3d::Identity();
    result.relative.push_back({log.stamp_s, result.relative.empty() ? decided : result.relative.back().T_map_frame * step});
    previous = decided;
    result.total_ms += log.estimate.preprocess_ms + log.estimate.register_ms + log.estimate.map_ms;
    result.trajectory.push_back({log.stamp_s, decided});
    result.frames.push_back(std::move(log));
    if (progress) progress(i + 1 - first, end - first);
  }
  return result;
}

}  // namespace rivermap::pipeline
