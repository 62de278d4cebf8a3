#include "client/pipeline/online_localizer.hpp"

#include <algorithm>

#include "client/pipeline/odometry_start.hpp"
#include "client/positioning/gnss_seed.hpp"
#include "client/positioning/heading_from_baseline.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::pipeline {

namespace {

constexpr double kMaxExtrapolation_s = 0.25;  ///< a FIX position this far past the newest epoch (5 Hz: one gap)

odometry::OdometryConfig odometryConfigFor(const BoatSetup& setup, const OnlineLocalizerConfig& config) {
  odometry::OdometryConfig odometry = config.pass.odometry;
  odometry.sweep_duration_s = 1.0 / setup.lidar_rate_hz;
  odometry.icp.level_prior = config.pass.level_prior;
  odometry::levelOnWater(odometry, setup.water_level_m, setup.extrinsics.T_body_lidar.translation().z());
  return odometry;
}

OnlineLocalizerConfig causal(OnlineLocalizerConfig config) {
  config.pass.seed.max_extrapolation_s = std::max(config.pass.seed.max_extrapolation_s, kMaxExtrapolation_s);
  return config;
}

}  // namespace

BoatSetup boatSetupOf(const dataset::PassDataset& pass, const std::string& lidar) {
  const auto& manifest = pass.manifest();
  BoatSetup setup;
  setup.extrinsics = {manifest.gnss.T_body_antenna, manifest.lidar(lidar).T_body_sensor};
  setup.lidar_rate_hz = manifest.lidar(lidar).rate_hz;
  setup.water_level_m = manifest.water_level_m;
  return setup;
}

OnlineLocalizer::OnlineLocalizer(const BoatSetup& setup, const OnlineLocalizerConfig& config)
    : config_(causal(config)), setup_(setup), odometry_(odometryConfigFor(setup, config)), corrector_(config.correction),
      reanchoring_(config.pass.reanchor), fix_gate_(config.pass.fix_gate) {}

void OnlineLocalizer::addGnss(const positioning::GnssObservation& observation) {
  if (!gnss_.empty() && observation.stamp_s <= gnss_.back().stamp_s) return;  // a repeat or out of order: the older stands
  gnss_.push_back(observation);
  // Forget old epochs now and then (a sweep looks back a fraction of a second, a start ten seconds).
  if (gnss_.size() % 256 == 0) {
    const double keep_from_s = observation.stamp_s - config_.gnss_history_s;
    gnss_.erase(gnss_.begin(), std::find_if(gnss_.begin(), gnss_.end(),
                                            [&](const auto& o) { return o.stamp_s >= keep_from_s; }));
  }
}

bool OnlineLocalizer::tryStart(double stamp_s) {
  const double period_s = 1.0 / setup_.lidar_rate_hz;
  // A baseline from the last seconds only (a boat joining mid-pass has the log's early epochs too), and not
  // from epochs after this sweep (a GNSS stream running ahead of the LiDAR's would start the boat ahead of it).
  const double not_before_s = stamp_s - positioning::BaselineSettings{}.max_window_s;
  const auto after_sweep = std::upper_bound(gnss_.begin(), gnss_.end(), stamp_s + period_s,
                                            [](double t, const auto& o) { return t < o.stamp_s; });
  const std::vector<positioning::GnssObservation> received(gnss_.begin(), after_sweep);
  const auto start = findOdometryStart({stamp_s, stamp_s + period_s}, 0, received, setup_.extrinsics, false,
                                       config_.pass.seed, not_before_s);
  if (!start || start->first_frame != 0) return false;  // no heading yet, or its epoch is after this sweep
  // The odom frame starts as the map frame; corrections and GNSS after a gap move it.
  odometry_.reset(start->T_map_lidar, start->motion_per_sweep, start->motion_sigma);
  reanchoring_.start(stamp_s, start->T_map_lidar.translation());
  started_ = true;
  return true;
}

std::optional<OnlineStep> OnlineLocalizer::step(const io::LidarCloud& cloud, double stamp_s) {
  if (!started_ && !tryStart(stamp_s)) return std::nullopt;
  OnlineStep out;
  out.stamp_s = stamp_s;
  Eigen::Isometry3d decided = Eigen::Isometry3d::Identity();  // odom frame
  FrameLog log;
  const auto reanchored = gnssSlamSweep(odometry_, reanchoring_, fix_gate_, gnss_, setup_.extrinsics, config_.pass, cloud,
                                        stamp_s, previous_odom_, corrector_.T_map_odom(), log, decided);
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

void replayPass(const dataset::PassDataset& pass, const std::string& lidar, OnlineLocalizer& localizer,
                std::size_t first_frame, std::size_t max_frames,
                const std::function<void(std::size_t, const OnlineStep&)>& on_step) {
  const auto& manifest = pass.manifest();
  const auto gnss = positioning::toObservations(nmea::readNmeaLog(pass.resolve(manifest.gnss.log)),
                                                geo::MapProjection(manifest.projection));
  const auto& frames = pass.frames(lidar);
  const double sweep_s = 1.0 / manifest.lidar(lidar).rate_hz;
  const std::size_t end = max_frames ? std::min(frames.size(), first_frame + max_frames) : frames.size();
  std::size_t next = 0;
  io::LidarCloud cloud;  // reused: no per-sweep allocation once grown
  for (std::size_t i = first_frame; i < end; ++i) {
    for (; next < gnss.size() && gnss[next].stamp_s <= frames[i].stamp_s + sweep_s; ++next) localizer.addGnss(gnss[next]);
    pass.loadFrame(lidar, i, cloud);
    if (const auto step = localizer.step(cloud, frames[i].stamp_s)) on_step(i, *step);
  }
}

}  // namespace rivermap::pipeline
