#include "client/positioning/pose_track.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "shared/core/input_error.hpp"

namespace rivermap::positioning {

Eigen::Matrix3d rotZ(double yaw_rad) { return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

double wrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * M_PI);
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

std::size_t frameBefore(const OdometryTrajectory& odometry, double stamp_s) {
  const auto it = std::upper_bound(odometry.begin(), odometry.end(), stamp_s,
                                   [](double t, const OdometryFrame& f) { return t < f.stamp_s; });
  return it == odometry.begin() ? 0 : static_cast<std::size_t>(it - odometry.begin() - 1);
}

Eigen::Isometry3d odometryPoseAt(const OdometryTrajectory& odometry, double stamp_s) {
  if (odometry.empty()) throw InputError("odometry: no frames to interpolate");
  if (stamp_s <= odometry.front().stamp_s) return odometry.front().T_odom_lidar;
  if (stamp_s >= odometry.back().stamp_s) return odometry.back().T_odom_lidar;
  const std::size_t i = frameBefore(odometry, stamp_s);
  const OdometryFrame& a = odometry[i];
  const OdometryFrame& b = odometry[i + 1];
  const double f = (stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(a.T_odom_lidar.linear())
                   .slerp(f, Eigen::Quaterniond(b.T_odom_lidar.linear()))
                   .toRotationMatrix();
  T.translation() = (1.0 - f) * a.T_odom_lidar.translation() + f * b.T_odom_lidar.translation();
  return T;
}

std::vector<double> travelledDistance_m(const OdometryTrajectory& odometry) {
  std::vector<double> d(odometry.size(), 0.0);
  for (std::size_t i = 1; i < odometry.size(); ++i)
    d[i] = d[i - 1] + (odometry[i].T_odom_lidar.translation() - odometry[i - 1].T_odom_lidar.translation()).norm();
  return d;
}

double distanceAt_m(const OdometryTrajectory& odometry, const std::vector<double>& distance_m, double stamp_s) {
  if (odometry.empty()) return 0.0;
  if (stamp_s <= odometry.front().stamp_s) return distance_m.front();
  if (stamp_s >= odometry.back().stamp_s) return distance_m.back();
  const std::size_t i = frameBefore(odometry, stamp_s);
  const double f = (stamp_s - odometry[i].stamp_s) / (odometry[i + 1].stamp_s - odometry[i].stamp_s);
  return (1.0 - f) * distance_m[i] + f * distance_m[i + 1];
}

void checkOdometry(const OdometryTrajectory& odometry, const char* where) {
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    const double t = odometry[i].stamp_s;
    if (!std::isfinite(t) || (i > 0 && t <= odometry[i - 1].stamp_s))
      throw InputError(std::string(where) + ": odometry frame " + std::to_string(i) + " has stamp " +
                       std::to_string(t) + ", not after the previous one");
  }
}

}  // namespace rivermap::positioning
