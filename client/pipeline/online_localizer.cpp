#include "client/pipeline/online_localizer.hpp"

#include "client/pipeline/odometry_start.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::pipeline {

namespace {

odometry::OdometryConfig odometryConfigFor(const dataset::PassDataset& pass, const OnlineLocalizerConfig& config) {
  const auto& manifest = pass.manifest();
  const auto& lidar = manifest.lidar(config.pass.lidar);
  odometry::OdometryConfig odometry = config.pass.odometry;
  odometry.sweep_duration_s = 1.0 / lidar.rate_hz;
  odometry.icp.level_prior = config.pass.level_prior;
  odometry::levelOnWater(odometry, manifest.water_level_m, lidar.T_body_sensor.translation().z());
  return odometry;
}

}  // namespace

OnlineLocalizer::OnlineLocalizer(const dataset::PassDataset& pass, const OnlineLocalizerConfig& config)
    : config_(config), odometry_(odometryConfigFor(pass, config)), corrector_(config.correction),
      reanchoring_(config.pass.reanchor), fix_gate_(config.pass.fix_gate) {
  const auto& manifest = pass.manifest();
  const auto& frames = pass.frames(config.pass.lidar);
  extrinsics_ = {manifest.gnss.T_body_antenna, manifest.lidar(config.pass.lidar).T_body_sensor};
  gnss_ = positioning::toObservations(nmea::readNmeaLog(pass.resolve(manifest.gnss.log)),
                                      geo::MapProjection(manifest.projection));
  // A boat starting mid-pass (the fleet splits passes) starts at the first FIX baseline from its first sweep.
  std::vector<double> stamps;
  stamps.reserve(frames.size());
  for (const auto& f : frames) stamps.push_back(f.stamp_s);
  const auto start = findOdometryStart(stamps, config.pass.first_frame, gnss_, extrinsics_, false);
  if (!start)
    throw InputError(pass.folder().string() + ": no RTK FIX baseline to start from in the GNSS log after sweep " +
                     std::to_string(config.pass.first_frame) + " (the boat needs one to place itself in the map)");
  first_frame_ = start->first_frame;
  // The odom frame starts as the map frame; corrections and GNSS after a gap move it.
  odometry_.reset(start->T_map_lidar, start->motion_per_sweep, start->motion_sigma);
  if (first_frame_ < frames.size()) reanchoring_.start(frames[first_frame_].stamp_s, start->T_map_lidar.translation());
}

OnlineStep OnlineLocalizer::step(const io::LidarCloud& cloud, double stamp_s) {
  OnlineStep out;
  out.stamp_s = stamp_s;
  Eigen::Isometry3d decided = Eigen::Isometry3d::Identity();  // odom frame
  FrameLog log;
  const auto reanchored = gnssSlamSweep(odometry_, reanchoring_, fix_gate_, gnss_, extrinsics_, config_.pass, cloud, stamp_s,
                                        previous_odom_, corrector_.T_map_odom(), log, decided);
  out.seeded_by_gnss = log.seeded_by_gnss;
  out.float_guarded = log.float_guarded;
  out.fix_refused = log.fix_refused;
  out.estimate = log.estimate;
  odometry_.integrate(stamp_s, decided, &out.estimate);
  corrector_.addOdometry(stamp_s, decided);
  // GNSS back after a gap moves the odom frame as a shore correction would (and pins the pose).
  if (reanchored) corrector_.anchorAt(stamp_s, *reanchored * decided);
  // While the FIX track settles, its fit so far places the boat better than the start's course-for-heading.
  out.T_map_lidar = reanchoring_.refined(corrector_.T_map_odom()).value_or(corrector_.T_map_odom()) * decided;
  // An RTK FIX pins the pose: the boat's uncertainty starts again from here.
  if (out.seeded_by_gnss) corrector_.resetUncertaintyAt(stamp_s);
  previous_odom_ = decided;
  last_outdoor_ = out.seeded_by_gnss;
  return out;
}

}  // namespace rivermap::pipeline
