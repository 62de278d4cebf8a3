#pragma once
// The odometry as the positioning sees it (one relative pose per LiDAR frame) and the small pose helpers the
// positioning modules share: yaw about map z, pose interpolation in time, travelled distance.
#include <Eigen/Geometry>
#include <vector>

namespace rivermap::positioning {

/// One LiDAR frame of the odometry. Only relative poses matter: the odom frame is arbitrary but taken as
/// gravity-aligned (z up), so that the map and odom frames differ by a yaw and a translation.
struct OdometryFrame {
  double stamp_s = 0.0;                                             ///< UTC s, the sweep stamp
  Eigen::Isometry3d T_odom_lidar = Eigen::Isometry3d::Identity();  ///< pose of the LiDAR in the odom frame
};
using OdometryTrajectory = std::vector<OdometryFrame>;

/// Where the antenna and the LiDAR sit on the boat (calibration).
struct Extrinsics {
  Eigen::Isometry3d T_body_antenna = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_body_lidar = Eigen::Isometry3d::Identity();
  /// The antenna phase centre in the LiDAR frame [m] (the lever arm the GNSS constraints go through).
  Eigen::Vector3d antennaInLidar_m() const { return T_body_lidar.inverse() * T_body_antenna.translation(); }
};

Eigen::Matrix3d rotZ(double yaw_rad);
double yawOf(const Eigen::Matrix3d& R);      ///< rotation about z of a z-y-x decomposition [rad]
double wrapAngle(double angle_rad);          ///< to (-pi, pi]

/// Interpolated odometry pose at `stamp_s` (linear position, slerp); clamped to the first/last frame outside
/// the odometry's time span. Throws InputError for an empty odometry.
Eigen::Isometry3d odometryPoseAt(const OdometryTrajectory& odometry, double stamp_s);
/// Index i of the last frame with stamp <= stamp_s (0 before the first frame).
std::size_t frameBefore(const OdometryTrajectory& odometry, double stamp_s);
/// Cumulative 3D distance travelled by the LiDAR origin at each frame [m]; starts at 0.
std::vector<double> travelledDistance_m(const OdometryTrajectory& odometry);
/// The travelled distance interpolated at `stamp_s` (clamped outside the span) [m].
double distanceAt_m(const OdometryTrajectory& odometry, const std::vector<double>& distance_m, double stamp_s);
/// Throws InputError unless stamps are finite and strictly increasing.
void checkOdometry(const OdometryTrajectory& odometry, const char* where);

}  // namespace rivermap::positioning
