#include "client/pipeline/pass_odometry.hpp"

#include <algorithm>

#include "client/pipeline/odometry_start.hpp"
#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::pipeline {

namespace {
constexpr double kMinMountingHeight_m = 0.3;  ///< a LiDAR this far above the water line sees the water below it
}  // namespace

positioning::OdometryTrajectory asOdometry(const Trajectory& trajectory) {
  positioning::OdometryTrajectory out;
  out.reserve(trajectory.size());
  for (const auto& pose : trajectory) out.push_back({pose.stamp_s, pose.T_map_frame});
  return out;
}

void loadPassGnss(const dataset::PassManifest& manifest, const std::filesystem::path& folder, const std::string& lidar,
                  PassOdometryResult& result) {
  result.extrinsics = {manifest.gnss.T_body_antenna, manifest.lidar(lidar).T_body_sensor};
  result.gnss = positioning::toObservations(nmea::readNmeaLog(folder / manifest.gnss.log),
                                            geo::MapProjection(manifest.projection));
}

void loadPassGnss(const dataset::PassDataset& pass, const std::string& lidar, PassOdometryResult& result) {
  loadPassGnss(pass.manifest(), pass.folder(), lidar, result);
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
    fix_map = positioning::lidarPositionFromFix(gnss, stamp_s, (T_map_odom * *previous_odom).linear(), extrinsics, config.seed);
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
    const auto floating = positioning::lidarPositionFromFloat(gnss, stamp_s, matched_map.linear(), extrinsics, config.seed);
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

/// The gauge value, checked against the level measured from the first FIX sweeps where the run can (GNSS
/// start, level prior on, water seen): what the level prior takes (registration::chooseWaterLevel).
PassWaterLevel startWaterLevel(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                               const OdometryStart& start, const PassOdometryResult& result) {
  PassWaterLevel level;
  level.gauge_m = config.gauge_water_level_m.value_or(pass.manifest().water_level_m);
  level.used_m = level.gauge_m;
  if (!config.measure_water_level || !config.level_prior || start.local_frame) return level;
  level.start = registration::estimateWaterLevel(startWaterLevelSamples(pass, config.lidar, start.first_frame, result.gnss,
                                                                       result.extrinsics, config.odometry.water));
  level.used_m = registration::chooseWaterLevel(level.gauge_m, level.start).level_m;
  return level;
}

}  // namespace

PassOdometryResult runPassOdometry(const dataset::PassDataset& pass, const PassOdometryConfig& config,
                                   const std::function<void(std::size_t, std::size_t)>& progress) {
  const auto& manifest = pass.manifest();
  const auto& lidar = manifest.lidar(config.lidar);
  const auto& frames = pass.frames(config.lidar);
  PassOdometryResult result;
  loadPassGnss(pass, config.lidar, result);
  if (config.ignore_gnss) {
    if (config.mode == Mode::kGnssSlam) throw InputError(pass.folder().string() + ": GNSS/SLAM cannot run without GNSS");
    result.gnss.clear();
  }

  // Start: the first FIX baseline (both modes: conventional SLAM needs a start pose in the map too), with the
  // motion from GNSS where it has any.
  std::vector<double> stamps;
  stamps.reserve(frames.size());
  for (const auto& f : frames) stamps.push_back(f.stamp_s);
  const auto start = findOdometryStart(stamps, config.first_frame, result.gnss, result.extrinsics, config.mode != Mode::kGnssSlam);
  if (!start)
    throw InputError(pass.folder().string() + ": no RTK FIX baseline to start from in the GNSS log (GNSS/SLAM needs one; "
                     "--mode conventional runs without GNSS in a local frame)");
  result.local_frame = start->local_frame;
  odometry::OdometryConfig odometry_config = config.odometry;
  odometry_config.sweep_duration_s = 1.0 / lidar.rate_hz;
  // The level prior needs the water's height. A local frame starts at the first sweep's sensor, so the water
  // lies the mounting height below it, when the LiDAR is mounted above the water line (the body origin); an
  // import without mountings (height 0) gets no level prior there.
  const double sensor_height_m = lidar.T_body_sensor.translation().z();
  odometry_config.icp.level_prior = config.level_prior && (!result.local_frame || sensor_height_m >= kMinMountingHeight_m);
  result.water_level = startWaterLevel(pass, config, *start, result);
  odometry::levelOnWater(odometry_config, result.local_frame ? -sensor_height_m : result.water_level.used_m, sensor_height_m);
  odometry::LidarOdometry odometry(odometry_config);
  const std::size_t first = start->first_frame;
  const Eigen::Isometry3d start_pose = start->T_map_lidar;
  odometry.reset(start_pose, start->motion_per_sweep, start->motion_sigma);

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
  result.water_level.pass = registration::estimateWaterLevel(runWaterLevelSamples(result, 1.0 / lidar.rate_hz));
  return result;
}

}  // namespace rivermap::pipeline
