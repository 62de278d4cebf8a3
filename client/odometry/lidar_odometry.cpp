#include "client/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>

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

}  // namespace

LidarOdometry::LidarOdometry(const OdometryConfig& config)
    : config_(config), preprocessor_(config.preprocess), icp_(config.icp), map_(config.map), water_(config.water) {
  recent_.reserve(static_cast<std::size_t>(std::max(config_.motion_window_sweeps, 2)) + 1);
}

void LidarOdometry::reset(const Eigen::Isometry3d& T_map_lidar, const Eigen::Isometry3d& motion_per_sweep) {
  map_.clear();
  recent_.clear();
  start_pose_ = T_map_lidar;
  seed_motion_ = motion_per_sweep;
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
  estimate.T_map_lidar = estimate.initial_guess;
  start = Clock::now();
  std::optional<registration::LevelObservation> level;
  if (config_.water_plane && config_.icp.level_prior) {
    const Eigen::Isometry3d& guess = estimate.initial_guess;
    estimate.water = water_.find(deskewed_, guess.linear().transpose() * Eigen::Vector3d::UnitZ(),
                                 config_.icp.level_height_m - config_.water_level_m);
    if (estimate.water)
      level = registration::LevelObservation{estimate.water->up_sensor, config_.water_level_m + estimate.water->height_m,
                                             config_.water.sigma_m, config_.water.sigma_rad};
  }
  if (!map_.empty() && !sampled_.empty()) {
    estimate.icp = icp_.align(sampled_, map_, estimate.initial_guess, level ? &*level : nullptr);
    estimate.matched = estimate.icp.inliers >= 6;
    if (estimate.matched) estimate.T_map_lidar = estimate.icp.T_map_sensor;
  }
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
  if (timing) timing->map_ms = msSince(start);
}

}  // namespace rivermap::odometry
