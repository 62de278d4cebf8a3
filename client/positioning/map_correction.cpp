#include "client/positioning/map_correction.hpp"

#include <algorithm>

namespace rivermap::positioning {

const char* toString(CorrectionVerdict verdict) {
  switch (verdict) {
    case CorrectionVerdict::kApplied: return "applied";
    case CorrectionVerdict::kRefusedDisagrees: return "refused: disagrees with the boat's estimate";
    case CorrectionVerdict::kRefusedOutOfHistory: return "refused: scan time outside the odometry history";
  }
  return "?";
}

Eigen::Matrix<double, 6, 1> poseDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = a.translation() - b.translation();
  const Eigen::AngleAxisd aa(a.linear() * b.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

MapCorrector::MapCorrector(const MapCorrectionConfig& config) : config_(config) {}

void MapCorrector::addOdometry(double stamp_s, const Eigen::Isometry3d& T_odom_lidar) {
  double distance = 0.0;
  if (!history_.empty())
    distance = history_.back().distance_m + (T_odom_lidar.translation() - history_.back().T_odom_lidar.translation()).norm();
  history_.push_back({stamp_s, T_odom_lidar, distance});
  while (history_.size() > 2 && history_.front().stamp_s < stamp_s - config_.history_s) history_.pop_front();
}

namespace {
// Products of rotations drift off orthonormality, and Isometry3d::inverse() assumes it: re-normalize
// whenever the frame is re-solved, or the error compounds from sweep to sweep.
Eigen::Isometry3d orthonormalized(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}
}  // namespace

void MapCorrector::anchorAt(double stamp_s, const Eigen::Isometry3d& T_map_lidar) {
  Eigen::Isometry3d T_odom_lidar;
  double distance = 0.0;
  if (!odometryAt(stamp_s, T_odom_lidar, distance)) return;
  T_map_odom_ = orthonormalized(T_map_lidar * T_odom_lidar.inverse());
  anchor_distance_m_ = distance;
}

void MapCorrector::resetUncertaintyAt(double stamp_s) {
  Eigen::Isometry3d unused;
  double distance = 0.0;
  if (odometryAt(stamp_s, unused, distance)) anchor_distance_m_ = distance;
}

bool MapCorrector::odometryAt(double stamp_s, Eigen::Isometry3d& T_odom_lidar, double& distance_m) const {
  if (history_.empty() || stamp_s < history_.front().stamp_s - 1e-6 || stamp_s > history_.back().stamp_s + 0.2)
    return false;
  const auto after = std::lower_bound(history_.begin(), history_.end(), stamp_s,
                                      [](const Sample& s, double t) { return s.stamp_s < t; });
  if (after == history_.end()) {  // just past the newest pose: hold it (at most one sweep)
    T_odom_lidar = history_.back().T_odom_lidar;
    distance_m = history_.back().distance_m;
    return true;
  }
  if (after == history_.begin() || after->stamp_s == stamp_s) {
    T_odom_lidar = after->T_odom_lidar;
    distance_m = after->distance_m;
    return true;
  }
  const Sample& a = *(after - 1);
  const Sample& b = *after;
  const double f = (stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
  T_odom_lidar = Eigen::Isometry3d::Identity();
  T_odom_lidar.linear() =
      Eigen::Quaterniond(a.T_odom_lidar.linear()).slerp(f, Eigen::Quaterniond(b.T_odom_lidar.linear())).toRotationMatrix();
  T_odom_lidar.translation() = (1.0 - f) * a.T_odom_lidar.translation() + f * b.T_odom_lidar.translation();
  distance_m = (1.0 - f) * a.distance_m + f * b.distance_m;
  return true;
}

Matrix6d MapCorrector::covarianceAt(double stamp_s) const {
  Eigen::Isometry3d unused;
  double distance = history_.empty() ? 0.0 : history_.back().distance_m;
  odometryAt(stamp_s, unused, distance);
  const double travelled = std::max(0.0, distance - anchor_distance_m_);
  const double sigma_m = config_.anchor_sigma_m + config_.sigma_per_m * travelled;
  const double sigma_yaw = config_.anchor_sigma_rad + config_.sigma_rad_per_m * travelled;
  const double z = config_.vertical_sigma_m, tilt = config_.tilt_sigma_rad;
  Matrix6d covariance = Matrix6d::Zero();
  covariance.diagonal() << sigma_m * sigma_m, sigma_m * sigma_m, z * z, tilt * tilt, tilt * tilt, sigma_yaw * sigma_yaw;
  return covariance;
}

CorrectionVerdict MapCorrector::apply(double scan_stamp_s, const Eigen::Isometry3d& T_map_lidar, const Matrix6d& covariance,
                                      double* mahalanobis2) {
  Eigen::Isometry3d T_odom_lidar;
  double distance = 0.0;
  if (!odometryAt(scan_stamp_s, T_odom_lidar, distance)) return CorrectionVerdict::kRefusedOutOfHistory;
  // The disagreement at the scan time, ours minus the server's, in the covariances' convention.
  const Eigen::Isometry3d ours = T_map_odom_ * T_odom_lidar;
  const Eigen::Matrix<double, 6, 1> r = poseDifference(ours, T_map_lidar);
  // Only x, y and yaw: the odom frame is gravity-aligned and its height is the water level's (the level prior
  // holds both), so a correction's height or tilt, which a band scan barely constrains, must not tilt it:
  // half a degree of pitch would put the boat 2 m off in height 200 m later.
  const int axes[3] = {0, 1, 5};
  const Matrix6d P6 = covarianceAt(scan_stamp_s);
  Eigen::Matrix3d P, S;
  Eigen::Vector3d r3;
  for (int i = 0; i < 3; ++i) {
    r3[i] = r[axes[i]];
    for (int j = 0; j < 3; ++j) {
      P(i, j) = P6(axes[i], axes[j]);
      S(i, j) = P6(axes[i], axes[j]) + covariance(axes[i], axes[j]);
    }
  }
  const Eigen::LDLT<Eigen::Matrix3d> S_ldlt(S);
  const double d2 = r3.dot(S_ldlt.solve(r3));
  if (mahalanobis2 != nullptr) *mahalanobis2 = d2;
  if (!(d2 <= config_.gate_chi2)) return CorrectionVerdict::kRefusedDisagrees;
  // The update of a Kalman filter: each axis moves towards the server by how much more the server knows
  // there (along a revetment the boat keeps its own estimate, across it the map's).
  const Eigen::Vector3d delta = -(P * S_ldlt.solve(r3));
  // A turn by delta_yaw about the boat's position, then the shift: stays within x, y, yaw.
  const Eigen::Vector3d at(ours.translation().x(), ours.translation().y(), 0.0);
  const Eigen::Isometry3d T_delta = Eigen::Translation3d(at + Eigen::Vector3d(delta.x(), delta.y(), 0.0)) *
                                    Eigen::AngleAxisd(delta.z(), Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(-at);
  const Eigen::Isometry3d corrected = T_delta * ours;
  T_map_odom_ = orthonormalized(corrected * T_odom_lidar.inverse());
  anchor_distance_m_ = distance;
  return CorrectionVerdict::kApplied;
}

}  // namespace rivermap::positioning
