#include "client/positioning/heading_from_baseline.hpp"

#include <cmath>

#include "client/positioning/pose_track.hpp"

namespace rivermap::positioning {
namespace {

BaselineHeading refused(HeadingRefusal why, BaselineHeading h) {
  h.valid = false;
  h.refusal = why;
  return h;
}

bool slower(double speed_mps, double min_mps) { return std::isfinite(speed_mps) && speed_mps < min_mps; }

}  // namespace

std::string_view toString(HeadingRefusal refusal) {
  switch (refusal) {
    case HeadingRefusal::kNone: return "none";
    case HeadingRefusal::kShortBaseline: return "short_baseline";
    case HeadingRefusal::kOutsideWindow: return "outside_window";
    case HeadingRefusal::kStopped: return "stopped";
    case HeadingRefusal::kTurningOnTheSpot: return "turning_on_the_spot";
    case HeadingRefusal::kNoPoints: return "no_points";
  }
  return "none";
}

BaselineHeading headingFromBaseline(const BaselinePoint& first, const BaselinePoint& second,
                                    const BaselineSettings& settings) {
  BaselineHeading h;
  const Eigen::Vector2d d = (second.p_map_antenna - first.p_map_antenna).head<2>();
  const double dt = second.stamp_s - first.stamp_s;
  h.baseline_m = d.norm();
  h.speed_mps = dt > 0.0 ? h.baseline_m / dt : 0.0;
  h.heading_rad = std::atan2(d.y(), d.x());
  // Both ends' noise across the baseline turns it by sigma * sqrt(2) / length.
  h.sigma_rad = std::hypot(first.sigma_horizontal_m, second.sigma_horizontal_m) / std::max(h.baseline_m, 1e-9);
  const bool odometry = first.T_odom_antenna && second.T_odom_antenna;
  if (odometry) h.yaw_change_rad = wrapAngle(yawOf(second.T_odom_antenna->linear()) - yawOf(first.T_odom_antenna->linear()));

  if (dt <= 0.0 || dt > settings.max_window_s) return refused(HeadingRefusal::kOutsideWindow, h);
  if (h.speed_mps < settings.min_speed_mps || slower(first.speed_mps, settings.min_speed_mps) ||
      slower(second.speed_mps, settings.min_speed_mps))
    return refused(HeadingRefusal::kStopped, h);
  if (h.baseline_m < settings.min_baseline_m) return refused(HeadingRefusal::kShortBaseline, h);
  if (std::abs(h.yaw_change_rad) > settings.max_yaw_change_rad) return refused(HeadingRefusal::kTurningOnTheSpot, h);

  if (odometry) {
    const Eigen::Vector2d q = (second.T_odom_antenna->translation() - first.T_odom_antenna->translation()).head<2>();
    h.yaw_map_odom_rad = wrapAngle(h.heading_rad - std::atan2(q.y(), q.x()));
    h.heading_rad = wrapAngle(h.yaw_map_odom_rad + yawOf(second.T_odom_antenna->linear()));
  }
  h.valid = true;
  h.refusal = HeadingRefusal::kNone;
  return h;
}

BaselineHeading latestBaselineHeading(const std::vector<BaselinePoint>& history, const BaselineSettings& settings) {
  if (history.size() < 2) return {};
  const BaselinePoint& newest = history.back();
  BaselineHeading answer = headingFromBaseline(history[history.size() - 2], newest, settings);
  std::optional<BaselineHeading> longest;
  // Newest first: the first valid pair reaching the preferred length (long enough for the GNSS noise, short
  // enough for the odometry's yaw drift), else the longest valid one inside the window.
  for (std::size_t i = history.size() - 1; i-- > 0;) {
    if (newest.stamp_s - history[i].stamp_s > settings.max_window_s) break;
    const BaselineHeading h = headingFromBaseline(history[i], newest, settings);
    if (h.valid && h.baseline_m >= settings.preferred_baseline_m) return h;
    if (h.valid && (!longest || h.baseline_m > longest->baseline_m)) longest = h;
    // A stop or a turn inside the window refuses the pairs that span it; report that reason.
    if (h.refusal == HeadingRefusal::kStopped || h.refusal == HeadingRefusal::kTurningOnTheSpot) answer = h;
  }
  return longest ? *longest : answer;
}

Eigen::Isometry3d initialLidarPose(const Eigen::Vector3d& p_map_antenna, double heading_rad,
                                   const Eigen::Isometry3d& T_body_antenna, const Eigen::Isometry3d& T_body_lidar,
                                   double roll_rad, double pitch_rad) {
  Eigen::Isometry3d T_map_body = Eigen::Isometry3d::Identity();
  T_map_body.linear() = (Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
  // The antenna's map position fixes the body origin through the lever arm rotated into the map.
  T_map_body.translation() = p_map_antenna - T_map_body.linear() * T_body_antenna.translation();
  return T_map_body * T_body_lidar;
}

}  // namespace rivermap::positioning
