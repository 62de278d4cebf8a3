#include "client/positioning/gnss_reanchoring.hpp"

#include <cmath>

namespace rivermap::positioning {

void GnssReanchoring::start(double stamp_s, const Eigen::Vector3d& p_odom_lidar) {
  beginSettling(stamp_s, p_odom_lidar, p_odom_lidar);  // the odom frame is the map frame at the start
}

void GnssReanchoring::beginSettling(double stamp_s, const Eigen::Vector3d& p_map_lidar, const Eigen::Vector3d& p_odom_lidar) {
  last_fix_s_ = stamp_s;
  last_fix_odom_ = p_odom_lidar;
  settling_ = true;
  track_.clear();
  track_.push_back({p_map_lidar.head<2>(), p_odom_lidar.head<2>()});
  track_length_m_ = 0.0;
  settle_start_s_ = stamp_s;
}

FixUse GnssReanchoring::use(double stamp_s) const {
  if (stamp_s - last_fix_s_ > settings_.after_gap_s) return FixUse::kReanchor;
  return settling_ ? FixUse::kSettle : FixUse::kSeed;
}

Eigen::Isometry3d GnssReanchoring::reanchor(double stamp_s, const Eigen::Vector3d& p_map_lidar,
                                            const Eigen::Vector3d& p_odom_lidar, const Eigen::Isometry3d& T_map_odom) {
  Eigen::Isometry3d out = T_map_odom;
  out.translation().head<2>() += (p_map_lidar - T_map_odom * p_odom_lidar).head<2>();
  beginSettling(stamp_s, p_map_lidar, p_odom_lidar);
  return out;
}

std::optional<Eigen::Isometry3d> GnssReanchoring::settle(double stamp_s, const Eigen::Vector3d& p_map_lidar,
                                                         const Eigen::Vector3d& p_odom_lidar,
                                                         const Eigen::Isometry3d& T_map_odom) {
  last_fix_s_ = stamp_s;
  last_fix_odom_ = p_odom_lidar;
  track_length_m_ += (p_map_lidar.head<2>() - track_.back().map).norm();
  track_.push_back({p_map_lidar.head<2>(), p_odom_lidar.head<2>()});
  if (track_length_m_ < settings_.settle_baseline_m && stamp_s - settle_start_s_ < settings_.max_settle_s) return std::nullopt;
  if (track_length_m_ < settings_.min_baseline_m) {  // too short for a yaw (slow or stopped): x and y only
    settling_ = false;
    return std::nullopt;
  }
  settling_ = false;
  return fit(T_map_odom);
}

std::optional<Eigen::Isometry3d> GnssReanchoring::withoutFix(const Eigen::Isometry3d& T_map_odom) {
  if (!settling_) return std::nullopt;
  settling_ = false;
  if (track_length_m_ < settings_.min_baseline_m) return std::nullopt;
  return fit(T_map_odom);
}

std::optional<Eigen::Isometry3d> GnssReanchoring::refined(const Eigen::Isometry3d& T_map_odom) const {
  if (!settling_ || track_length_m_ < settings_.refine_from_m) return std::nullopt;
  return fit(T_map_odom);
}

Eigen::Isometry3d GnssReanchoring::fit(const Eigen::Isometry3d& T_map_odom) const {
  // 2D rotation and translation of the odom track onto the FIX track (least squares, centred).
  Eigen::Vector2d cm = Eigen::Vector2d::Zero(), co = Eigen::Vector2d::Zero();
  for (const Pair& p : track_) cm += p.map, co += p.odom;
  cm /= static_cast<double>(track_.size());
  co /= static_cast<double>(track_.size());
  double sin_sum = 0.0, cos_sum = 0.0;
  for (const Pair& p : track_) {
    const Eigen::Vector2d m = p.map - cm, o = p.odom - co;
    sin_sum += o.x() * m.y() - o.y() * m.x();
    cos_sum += o.dot(m);
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation().head<2>() = cm - out.linear().topLeftCorner<2, 2>() * co;
  out.translation().z() = T_map_odom.translation().z();
  return out;
}

}  // namespace rivermap::positioning
