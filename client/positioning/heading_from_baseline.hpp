#pragma once
// Paper step 2, the initial pose: the heading from the baseline between two antenna positions of the
// trajectory (not while stopped or turning on the spot), then the LiDAR pose from the antenna position, the
// heading and the antenna-to-LiDAR lever arm and rotation.
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace rivermap::positioning {

struct BaselineSettings {
  double min_baseline_m = 2.0;        ///< shorter baselines leave the direction to the GNSS noise [m]
  double preferred_baseline_m = 10.0; ///< latestBaselineHeading takes the newest pair this long [m]
  double max_window_s = 10.0;         ///< the two points at most this far apart in time [s]
  double min_speed_mps = 0.3;         ///< below: stopped [m/s]
  double max_yaw_change_rad = 0.087;  ///< odometry yaw change between the points above which the boat turned (5 deg) [rad]
};

/// One trajectory point: an antenna position and, when known, the speed and the odometry's pose of the
/// antenna (its rotation should be the body's, e.g. T_odom_lidar * T_lidar_antenna).
struct BaselinePoint {
  double stamp_s = 0.0;                                     ///< UTC s
  Eigen::Vector3d p_map_antenna = Eigen::Vector3d::Zero();  ///< [m]
  double sigma_horizontal_m = 0.03;                         ///< 1-sigma per axis [m]
  double speed_mps = std::numeric_limits<double>::quiet_NaN();     ///< over ground [m/s]; NaN unknown
  std::optional<Eigen::Isometry3d> T_odom_antenna;          ///< odometry pose at stamp_s, when available
};

enum class HeadingRefusal { kNone, kShortBaseline, kOutsideWindow, kStopped, kTurningOnTheSpot, kNoPoints };
std::string_view toString(HeadingRefusal refusal);

struct BaselineHeading {
  bool valid = false;
  HeadingRefusal refusal = HeadingRefusal::kNoPoints;
  /// Map frame, counter-clockwise from +x [rad]: with odometry, the heading of the odometry frame's x at the
  /// second point (yaw_map_odom + odometry yaw), free of the crab angle; without, the baseline's direction.
  double heading_rad = 0.0;
  /// With odometry: the yaw that maps the odometry baseline onto the GNSS baseline [rad]; NaN without.
  double yaw_map_odom_rad = std::numeric_limits<double>::quiet_NaN();
  double sigma_rad = 0.0;   ///< 1-sigma of the direction from the two positions' noise [rad]
  double baseline_m = 0.0;  ///< horizontal distance between the points [m]
  double speed_mps = 0.0;   ///< baseline / time between the points [m/s]
  double yaw_change_rad = 0.0;  ///< odometry yaw change between the points (0 without odometry) [rad]
};

/// The heading from two points; `second` is the later one. Refuses (valid = false, with the reason) a
/// baseline shorter than min_baseline_m or longer in time than max_window_s, a stopped boat (mean speed or a
/// point's own speed below min_speed_mps), and a turn larger than max_yaw_change_rad between the points,
/// where the baseline direction is not the boat's heading.
BaselineHeading headingFromBaseline(const BaselinePoint& first, const BaselinePoint& second,
                                    const BaselineSettings& settings = {});

/// The heading at the newest point of `history` (sorted by time): paired with the newest earlier point at
/// least preferred_baseline_m away that passes every check, else the longest valid pair in the window, else
/// the refusal (a stop or turn inside the window when there was one).
BaselineHeading latestBaselineHeading(const std::vector<BaselinePoint>& history,
                                      const BaselineSettings& settings = {});

/// T_map_lidar from the antenna position, a heading (of the body x axis, map frame, CCW from +x) and the
/// calibration; roll and pitch of the body from an inclinometer/IMU when given, else level (0).
Eigen::Isometry3d initialLidarPose(const Eigen::Vector3d& p_map_antenna, double heading_rad,
                                   const Eigen::Isometry3d& T_body_antenna, const Eigen::Isometry3d& T_body_lidar,
                                   double roll_rad = 0.0, double pitch_rad = 0.0);

}  // namespace rivermap::positioning
