#include "client/positioning/seamless_estimator.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "shared/core/input_error.hpp"

namespace rivermap::positioning {
namespace {

using nmea::SolutionKind;

const Eigen::Matrix3d kS = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 0).finished();


}  // namespace

SeamlessEstimator::SeamlessEstimator(const Extrinsics& extrinsics, const SeamlessSettings& settings)
    : extrinsics_(extrinsics), settings_(settings), v_(extrinsics.antennaInLidar_m()) {}

void SeamlessEstimator::addGnss(const GnssObservation& observation) { queue_.push_back(observation); }

Eigen::Isometry3d SeamlessEstimator::odometryAt(double stamp_s) const {
  if (!previous_ || stamp_s >= current_->stamp_s) return current_->T_odom_lidar;
  OdometryTrajectory pair{*previous_, *current_};
  return odometryPoseAt(pair, stamp_s);
}

void SeamlessEstimator::predict(const OdometryFrame& frame) {
  if (!initialized_ || !previous_) return;
  const Eigen::Isometry3d& a = previous_->T_odom_lidar;
  Eigen::Vector3d step = frame.T_odom_lidar.translation() - a.translation();
  // A step that breaks the odometry's velocity by more than max_odometry_jump_m is a jump, not motion (a
  // GNSS-seeded odometry such as the pipeline's snaps back by metres when FIX returns, a correction this
  // filter has or will have from the same FIX): the previous velocity's step is applied instead and the jump
  // added as noise, so the next FIX is taken instead of being gated for reacquire_after_s.
  const double dt = frame.stamp_s - previous_->stamp_s;
  const double jump = previous_velocity_ ? (step - *previous_velocity_ * dt).norm() : 0.0;
  const bool jumped = jump > settings_.max_odometry_jump_m;
  if (jumped) step = *previous_velocity_ * dt;
  else previous_velocity_ = step / dt;
  const double dist = step.norm();
  const double turn = std::abs(wrapAngle(yawOf(frame.T_odom_lidar.linear()) - yawOf(a.linear())));
  const Eigen::Matrix3d Rz = rotZ(x_(3));
  x_.head<3>() += Rz * step;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F.block<3, 1>(0, 3) = kS * Rz * step;
  // Odometry drift is mostly systematic (scale, yaw rate): its sigma grows linearly with the distance D since
  // the last GNSS update, so each frame adds sigma^2 ((D + d)^2 - D^2) instead of a random walk's sigma^2 d.
  const double D = distance_since_update_m_;
  const double grow = 2.0 * D * dist + dist * dist;
  const double var_t = std::max(settings_.min_sigma_m * settings_.min_sigma_m,
                                settings_.odometry_sigma_per_m * settings_.odometry_sigma_per_m * grow);
  const double turn_sigma = settings_.yaw_sigma_per_rad * turn;
  const double var_r = settings_.yaw_sigma_per_m * settings_.yaw_sigma_per_m * grow + turn_sigma * turn_sigma;
  distance_since_update_m_ += dist;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q.topLeftCorner<3, 3>() = (var_t + (jumped ? jump * jump : 0.0)) * Eigen::Matrix3d::Identity();
  Q(3, 3) = var_r;
  P_ = F * P_ * F.transpose() + Q;
}

void SeamlessEstimator::tryInitialize(const GnssObservation& o, const Eigen::Isometry3d& T_odom_lidar_at) {
  if (!o.isFix()) return;
  Eigen::Isometry3d T_odom_antenna = T_odom_lidar_at;
  T_odom_antenna.translation() = T_odom_lidar_at * v_;
  history_.push_back({o.stamp_s, o.p_map_antenna, o.sigma_horizontal_m, o.speed_mps, T_odom_antenna});
  const BaselineHeading h = latestBaselineHeading(history_, settings_.baseline);
  if (!h.valid) return;
  // Paper step 2: the antenna position and the baseline's yaw place the LiDAR through the lever arm.
  x_(3) = h.yaw_map_odom_rad;
  x_.head<3>() = o.p_map_antenna - rotZ(x_(3)) * T_odom_lidar_at.linear() * v_;
  x_.head<3>() += rotZ(x_(3)) * (current_->T_odom_lidar.translation() - T_odom_lidar_at.translation());
  P_.setZero();
  P_.diagonal() << o.sigma_horizontal_m * o.sigma_horizontal_m, o.sigma_horizontal_m * o.sigma_horizontal_m,
      o.sigma_vertical_m * o.sigma_vertical_m, h.sigma_rad * h.sigma_rad;
  initialized_ = true;
  last_accepted_fix_s_ = o.stamp_s;
  history_.clear();
}

void SeamlessEstimator::update(const GnssObservation& o, const Eigen::Isometry3d& T_odom_lidar_at) {
  // The antenna at the epoch, seen from the current frame's LiDAR through the odometry in between.
  const Eigen::Vector3d w = T_odom_lidar_at * v_ - current_->T_odom_lidar.translation();
  const Eigen::Matrix3d Rz = rotZ(x_(3));
  const Eigen::Vector3d y = o.p_map_antenna - (x_.head<3>() + Rz * w);
  Eigen::Matrix<double, 3, 4> H;
  H.leftCols<3>().setIdentity();
  H.col(3) = kS * Rz * w;
  const double scale = o.kind == SolutionKind::kRtkFloat ? settings_.float_sigma_scale : 1.0;
  const Eigen::Vector3d sigma = scale * Eigen::Vector3d(o.sigma_horizontal_m, o.sigma_horizontal_m, o.sigma_vertical_m);
  Eigen::Matrix3d S = H * P_ * H.transpose() + Eigen::Matrix3d(sigma.cwiseProduct(sigma).asDiagonal());
  const double d2 = y.dot(S.ldlt().solve(y));
  log_.innovation_m = y.norm();
  log_.mahalanobis2 = d2;
  // A FIX refused for longer than any wrong fix lasts means the estimate drifted, not the fix: take it.
  const bool reacquire = o.isFix() && o.stamp_s - last_accepted_fix_s_ > settings_.reacquire_after_s;
  if (d2 > settings_.gate_chi2 && !reacquire) {
    ++log_.gnss_rejected;
    return;
  }
  if (d2 > settings_.gate_chi2) {
    P_.topLeftCorner<3, 3>() += Eigen::Matrix3d(y.cwiseProduct(y).asDiagonal());
    // The gain must use the inflated P's innovation covariance: with the stale S, K = P_inflated H' S^-1
    // reached ~100 (a 2 m innovation moved the estimate 200 m, and P went wrong with it).
    S = H * P_ * H.transpose() + Eigen::Matrix3d(sigma.cwiseProduct(sigma).asDiagonal());
  }
  const Eigen::Matrix<double, 4, 3> K = P_ * H.transpose() * S.inverse();
  x_ += K * y;
  const Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + K * Eigen::Matrix3d(sigma.cwiseProduct(sigma).asDiagonal()) * K.transpose();
  ++log_.gnss_used;
  // Only a FIX ends the drift: FLOAT errors are correlated over seconds, so they bound it without ending it.
  if (o.isFix()) {
    distance_since_update_m_ = 0.0;
    last_accepted_fix_s_ = o.stamp_s;
  }
}

void SeamlessEstimator::apply(const GnssObservation& o) {
  if (o.isFix()) last_fix_stamp_s_ = o.stamp_s;
  if (!settings_.kinds.accepts(o.kind)) return;
  // An epoch older than the odometry's span (before the first frame, e.g. the pipeline's odometry starts at
  // the first FIX baseline, after the GNSS log) has no odometry pose: odometryAt would clamp it to a frame's,
  // so every such epoch got the same odometry position, a zero odometry baseline of direction atan2(0, 0) = 0,
  // and the initial odom-to-map yaw became the GNSS course (-98 deg on the tiny survey: divergence to 1e5 m).
  if (o.stamp_s < (previous_ ? previous_->stamp_s : current_->stamp_s)) return;
  const Eigen::Isometry3d T_at = odometryAt(o.stamp_s);
  if (!initialized_) tryInitialize(o, T_at);
  else update(o, T_at);
}

StampedPose SeamlessEstimator::addFrame(const OdometryFrame& frame) {
  if (current_ && frame.stamp_s <= current_->stamp_s)
    throw InputError("seamless estimator: frame stamp " + std::to_string(frame.stamp_s) + " not after " +
                     std::to_string(current_->stamp_s));
  previous_ = current_;
  predict(frame);
  current_ = frame;
  log_ = SeamlessFrameLog{};
  log_.stamp_s = frame.stamp_s;
  std::size_t used_count = 0;
  for (; used_count < queue_.size() && queue_[used_count].stamp_s <= frame.stamp_s; ++used_count) apply(queue_[used_count]);
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(used_count));
  log_.initialized = initialized_;
  log_.mode = frame.stamp_s - last_fix_stamp_s_ <= settings_.mode_timeout_s ? GnssMode::kOutdoor : GnssMode::kIndoor;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(P_.topLeftCorner<2, 2>());
  log_.sigma_horizontal_m = std::sqrt(std::max(0.0, eig.eigenvalues().maxCoeff()));
  StampedPose pose{frame.stamp_s, frame.T_odom_lidar};
  if (initialized_) {
    pose.T_map_frame.linear() = rotZ(x_(3)) * frame.T_odom_lidar.linear();
    pose.T_map_frame.translation() = x_.head<3>();
  }
  return pose;
}

SeamlessResult runSeamless(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                           const Extrinsics& extrinsics, const SeamlessSettings& settings) {
  SeamlessEstimator estimator(extrinsics, settings);
  SeamlessResult result;
  std::size_t next = 0;
  for (const OdometryFrame& frame : odometry) {
    for (; next < observations.size() && observations[next].stamp_s <= frame.stamp_s; ++next)
      estimator.addGnss(observations[next]);
    result.poses.push_back(estimator.addFrame(frame));
    result.log.push_back(estimator.lastLog());
  }
  return result;
}

}  // namespace rivermap::positioning
