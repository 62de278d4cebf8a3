#include "client/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace rivermap::odometry {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

// T scaled to a fraction of itself (rotation vector and translation scaled alike).
Eigen::Isometry3d scaleMotion(const Eigen::Isometry3d& T, double fraction) {
  const Eigen::AngleAxisd rotation(T.rotation());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(rotation.angle() * fraction, rotation.axis()).toRotationMatrix();
  out.translation() = T.translation() * fraction;
  return out;
}

// `guess` turned by the smallest rotation that puts the observed up axis on the map's, at the observed height.
Eigen::Isometry3d levelledOnWater(const Eigen::Isometry3d& guess, const registration::LevelObservation& level) {
  const Eigen::Vector3d up_map = guess.linear() * level.up_sensor;
  Eigen::Isometry3d out = guess;
  out.linear() = Eigen::Quaterniond::FromTwoVectors(up_map, Eigen::Vector3d::UnitZ()).toRotationMatrix() * guess.linear();
  out.translation().z() = level.map_z_m;
  return out;
}

}  // namespace

LidarOdometry::LidarOdometry(const OdometryConfig& config)
    : config_(config), preprocessor_(config.preprocess), icp_(config.icp), map_(config.map), water_(config.water) {
  recent_.reserve(static_cast<std::size_t>(std::max(config_.motion_window_sweeps, 2)) + 1);
}

void LidarOdometry::reset(const Eigen::Isometry3d& T_map_lidar, const Eigen::Isometry3d& motion_per_sweep,
                          const std::optional<AxisSigmas>& motion_sigma) {
  map_.clear();
  recent_.clear();
  start_pose_ = T_map_lidar;
  seed_motion_ = motion_per_sweep;
  const AxisSigmas& sigma = motion_sigma ? *motion_sigma : config_.motion.unknown;
  for (std::size_t a = 0; a < 6; ++a) motion_variance_[a] = sigma[a] * sigma[a];
  last_informed_.fill(false);
}

void LidarOdometry::loseMotion() {
  for (std::size_t a = 0; a < 2; ++a) motion_variance_[a] = std::max(motion_variance_[a], config_.motion.unknown[a] * config_.motion.unknown[a]);
}

AxisSigmas LidarOdometry::motionSigma() const {
  AxisSigmas sigma{};
  for (std::size_t a = 0; a < 6; ++a) sigma[a] = std::sqrt(motion_variance_[a]);
  return sigma;
}

// The ICP settings of one match seeded by the motion model. A known guess keeps the configured prior (and
// degenerate directions held at it). An unknown one (a start without a velocity) must not hold anything: its
// pull in x and y weakens as (nominal / sigma)^2, and degenerate directions are left to the scan. Weakening the
// prior gradually as an axis goes unseen was measured and left out: on tiny's conventional 15 s (library
// defaults, no level prior) the final error went 0.73 -> 0.96 m, because along walls the axes it weakens are
// the ones the scan barely sees.
registration::IcpConfig LidarOdometry::icpConfigFor(const AxisSigmas& guess_sigma, bool guess_unknown) const {
  registration::IcpConfig icp = config_.icp;
  if (!guess_unknown) return icp;
  for (std::size_t a = 0; a < 2; ++a) {
    const double ratio = config_.motion.nominal[a] / std::max(guess_sigma[a], config_.motion.nominal[a]);
    icp.prior_information[a] *= ratio * ratio;
  }
  icp.remap_degenerate = false;
  return icp;
}

// A constant-velocity model's step: it drifts by `change` each sweep and is measured on the axes the last
// match saw (a scalar Kalman update per axis, the measurement's sigma `measured`).
void LidarOdometry::updateMotionVariance() {
  const MotionUncertainty& m = config_.motion;
  for (std::size_t a = 0; a < 6; ++a) {
    double& v = motion_variance_[a];
    v += m.change[a] * m.change[a];
    const double r = m.measured[a] * m.measured[a];
    if (last_informed_[a]) v = v * r / (v + r);
  }
}

Eigen::Isometry3d LidarOdometry::predict(double stamp_s) const {
  if (recent_.empty()) return start_pose_;
  if (recent_.size() == 1) return recent_.back().second * seed_motion_;
  const auto& [t0, T0] = recent_.front();
  const auto& [t1, T1] = recent_.back();
  const double dt = t1 - t0;
  if (dt <= 0.0) return T1;
  return T1 * scaleMotion(T0.inverse() * T1, (stamp_s - t1) / dt);
}

FrameEstimate LidarOdometry::process(const io::LidarCloud& cloud, double stamp_s, const std::optional<Eigen::Isometry3d>& prior) {
  FrameEstimate estimate = match(cloud, stamp_s, prior);
  integrate(stamp_s, estimate.T_map_lidar, &estimate);
  return estimate;
}

FrameEstimate LidarOdometry::match(const io::LidarCloud& cloud, double stamp_s, const std::optional<Eigen::Isometry3d>& prior) {
  FrameEstimate estimate;
  estimate.stamp_s = stamp_s;
  // Motion during this sweep from the mean motion over the window (constant velocity).
  Eigen::Isometry3d motion_over_sweep = seed_motion_;
  if (recent_.size() >= 2 && recent_.back().first > recent_.front().first)
    motion_over_sweep = scaleMotion(recent_.front().second.inverse() * recent_.back().second,
                                    config_.sweep_duration_s / (recent_.back().first - recent_.front().first));
  auto start = Clock::now();
  estimate.preprocess = preprocessor_.process(cloud, motion_over_sweep, config_.sweep_duration_s, deskewed_, sampled_);
  estimate.preprocess_ms = msSince(start);

  estimate.initial_guess = prior ? *prior : predict(stamp_s);
  estimate.seeded_by_prior = prior.has_value();
  const AxisSigmas guess_sigma = prior ? config_.motion.nominal : motionSigma();
  estimate.guess_sigma_m = std::max(guess_sigma[0], guess_sigma[1]);
  const bool guess_unknown = estimate.guess_sigma_m > config_.motion.acquire_sigma_m;
  start = Clock::now();
  if (guess_unknown && !map_.empty() && !sampled_.empty()) {
    registration::TranslationSearchConfig search = config_.motion.search;
    search.radius_m = std::min(search.radius_m, 3.0 * estimate.guess_sigma_m);
    estimate.initial_guess = registration::searchTranslation(sampled_, map_, estimate.initial_guess, search).T_map_sensor;
    estimate.searched = true;
  }
  estimate.T_map_lidar = estimate.initial_guess;
  std::optional<registration::LevelObservation> level;
  if (config_.water_plane && config_.icp.level_prior) {
    const Eigen::Isometry3d& guess = estimate.initial_guess;
    estimate.water = water_.find(deskewed_, guess.linear().transpose() * Eigen::Vector3d::UnitZ(),
                                 config_.icp.level_height_m - config_.water_level_m);
    if (estimate.water)
      level = registration::LevelObservation{estimate.water->up_sensor, config_.water_level_m + estimate.water->height_m,
                                             config_.water.sigma_m, config_.water.sigma_rad};
  }
  last_informed_.fill(false);
  // The first sweep has nothing to match: the water places it level (a start pose from GNSS or a local frame
  // assumes a level boat, and the local map would keep the start's roll and pitch of up to a few degrees).
  if (map_.empty() && estimate.water) estimate.T_map_lidar = levelledOnWater(estimate.initial_guess, *level);
  if (!map_.empty() && !sampled_.empty()) {
    if (!prior) icp_.setConfig(icpConfigFor(guess_sigma, guess_unknown));
    else icp_.setConfig(config_.icp);
    estimate.icp = icp_.align(sampled_, map_, estimate.initial_guess, level ? &*level : nullptr);
    estimate.matched = estimate.icp.inliers >= 6;
    if (estimate.matched) estimate.T_map_lidar = estimate.icp.T_map_sensor;
    for (std::size_t a = 0; a < 6; ++a) last_informed_[a] = estimate.matched && !estimate.icp.degeneracy.axis_degenerate[a];
  }
  // A FIX seed places the sweep in x and y whatever the scan sees.
  if (prior) last_informed_[0] = last_informed_[1] = true;
  estimate.register_ms = msSince(start);
  return estimate;
}

void LidarOdometry::shiftMotionHistory(const Eigen::Isometry3d& T_new_old) {
  for (auto& [stamp_s, T] : recent_) T = T_new_old * T;
}

void LidarOdometry::integrate(double stamp_s, const Eigen::Isometry3d& T_map_lidar, FrameEstimate* timing) {
  const auto start = Clock::now();
  to_insert_.clear();
  for (const auto& p : preprocessor_.mapPoints()) to_insert_.push_back(T_map_lidar * p);
  map_.insert(to_insert_);
  // Forgetting scans every voxel: do it once a second, not every sweep.
  if (++frames_since_prune_ >= 10) {
    map_.removeFarFrom(T_map_lidar.translation());
    frames_since_prune_ = 0;
  }
  if (recent_.size() >= static_cast<std::size_t>(std::max(config_.motion_window_sweeps, 2))) recent_.erase(recent_.begin());
  recent_.emplace_back(stamp_s, T_map_lidar);
  updateMotionVariance();
  if (timing) timing->map_ms = msSince(start);
}

}  // namespace rivermap::odometry
