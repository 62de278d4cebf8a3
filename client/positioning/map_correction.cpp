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
  const double sigma_rad = config_.anchor_sigma_rad + config_.sigma_rad_per_m * travelled;
  Matrix6d covariance = Matrix6d::Zero();
  covariance.diagonal() << sigma_m * sigma_m, sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad,
      sigma_rad * sigma_rad, sigma_rad * sigma_rad;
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
  const Matrix6d S = covarianceAt(scan_stamp_s) + covariance;
  const double d2 = r.dot(S.ldlt().solve(r));
  if (mahalanobis2 != nullptr) *mahalanobis2 = d2;
  if (!(d2 <= config_.gate_chi2)) return CorrectionVerdict::kRefusedDisagrees;
  T_map_odom_ = orthonormalized(T_map_lidar * T_odom_lidar.inverse());
  anchor_distance_m_ = distance;
  return CorrectionVerdict::kApplied;
}

}  // namespace rivermap::positioning
