#include "client/positioning/offline_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "shared/core/input_error.hpp"

namespace rivermap::positioning {
namespace {

enum class GapRule { kInterpolate, kTraverse, kByLength };

/// An accepted FIX epoch: where the GNSS and the odometry put the antenna, and how far the boat had come.
struct Anchor {
  double stamp_s = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< map
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< odom
  double d_m = 0.0;
};

/// An odom-to-map yaw and the travelled distance it belongs to (its window's centroid).
struct Azimuth {
  double yaw_rad = 0.0;
  double d_m = 0.0;
};

/// The inputs shared by every gap of one pass.
struct Pass {
  const OdometryTrajectory& odometry;
  Eigen::Vector3d v;            ///< antenna in the LiDAR frame
  std::vector<double> dist_m;   ///< per frame
  std::vector<Anchor> anchors;
  std::vector<Azimuth> back, forward;  ///< per anchor: from the window before it / after it
};

/// 2D least-squares rotation of the odometry points onto the map points (centred), over anchors [lo, hi).
std::optional<Azimuth> fitAzimuth(const std::vector<Anchor>& a, std::size_t lo, std::size_t hi, double min_span_m) {
  if (hi <= lo + 1 || a[hi - 1].d_m - a[lo].d_m < min_span_m) return std::nullopt;
  Eigen::Vector3d cp = Eigen::Vector3d::Zero(), cq = Eigen::Vector3d::Zero();
  double cd = 0.0;
  for (std::size_t i = lo; i < hi; ++i) cp += a[i].p, cq += a[i].q, cd += a[i].d_m;
  const double n = static_cast<double>(hi - lo);
  cp /= n, cq /= n, cd /= n;
  double sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    const Eigen::Vector2d p = (a[i].p - cp).head<2>(), q = (a[i].q - cq).head<2>();
    sin_sum += q.x() * p.y() - q.y() * p.x();
    cos_sum += q.dot(p);
  }
  return Azimuth{std::atan2(sin_sum, cos_sum), cd};
}

std::size_t firstAtOrAfter(const std::vector<Anchor>& a, double d_m) {
  return static_cast<std::size_t>(
      std::lower_bound(a.begin(), a.end(), d_m, [](const Anchor& x, double d) { return x.d_m < d; }) - a.begin());
}

void fitAzimuths(Pass& pass, const OfflineSettings& s) {
  const auto& a = pass.anchors;
  const auto whole = fitAzimuth(a, 0, a.size(), s.min_azimuth_baseline_m);
  if (!whole) throw InputError("offline trajectory: the FIX epochs span less than " +
                               std::to_string(s.min_azimuth_baseline_m) + " m, no azimuth to georeference the odometry");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::size_t lo = firstAtOrAfter(a, a[i].d_m - s.azimuth_window_m);
    const std::size_t hi = firstAtOrAfter(a, a[i].d_m + s.azimuth_window_m + 1e-9);
    const auto back = fitAzimuth(a, lo, i + 1, s.min_azimuth_baseline_m);
    const auto fwd = fitAzimuth(a, i, hi, s.min_azimuth_baseline_m);
    const auto around = fitAzimuth(a, lo, hi, s.min_azimuth_baseline_m);
    pass.back.push_back(back ? *back : around ? *around : *whole);
    pass.forward.push_back(fwd ? *fwd : around ? *around : *whole);
  }
}

Pass makePass(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& obs,
              const std::vector<bool>& rejected, const Extrinsics& extrinsics, const OfflineSettings& s) {
  Pass pass{odometry, extrinsics.antennaInLidar_m(), travelledDistance_m(odometry), {}, {}, {}};
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double t = obs[i].stamp_s;
    if (!obs[i].isFix() || rejected[i] || t < odometry.front().stamp_s || t > odometry.back().stamp_s) continue;
    if (!pass.anchors.empty() && t <= pass.anchors.back().stamp_s) continue;
    pass.anchors.push_back({t, obs[i].p_map_antenna, odometryPoseAt(odometry, t) * pass.v,
                            distanceAt_m(odometry, pass.dist_m, t)});
  }
  fitAzimuths(pass, s);
  return pass;
}

/// The odom-to-map yaw at travelled distance d, linear between the two azimuths (angular misclosure
/// distributed in proportion to distance), constant outside them.
double yawAt(const Azimuth& from, const Azimuth& to, double d_m) {
  const double span = to.d_m - from.d_m;
  const double f = span > 1e-6 ? std::clamp((d_m - from.d_m) / span, 0.0, 1.0) : 0.5;
  return from.yaw_rad + f * wrapAngle(to.yaw_rad - from.yaw_rad);
}

StampedPose lidarPose(const Pass& pass, std::size_t frame, const Eigen::Vector3d& p_map_antenna, double yaw_rad) {
  StampedPose pose{pass.odometry[frame].stamp_s, Eigen::Isometry3d::Identity()};
  pose.T_map_frame.linear() = rotZ(yaw_rad) * pass.odometry[frame].T_odom_lidar.linear();
  pose.T_map_frame.translation() = p_map_antenna - pose.T_map_frame.linear() * pass.v;
  return pose;
}

Eigen::Vector3d antennaInOdom(const Pass& pass, std::size_t frame) { return pass.odometry[frame].T_odom_lidar * pass.v; }

/// Paper 3a over the frames [f0, f1) of the gap between anchors k and k+1.
void interpolateGap(const Pass& pass, std::size_t k, std::size_t f0, std::size_t f1, Trajectory& out) {
  const Anchor& a = pass.anchors[k];
  const Anchor& b = pass.anchors[k + 1];
  for (std::size_t i = f0; i < f1; ++i) {
    const double f = (pass.odometry[i].stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
    out[i] = lidarPose(pass, i, (1.0 - f) * a.p + f * b.p, yawAt(pass.back[k], pass.forward[k + 1], pass.dist_m[i]));
  }
}

/// Paper 3b over the frames [f0, f1): legs turned by the distributed azimuth, then the compass rule.
void traverseGap(const Pass& pass, std::size_t k, std::size_t f0, std::size_t f1, Trajectory& out) {
  const Anchor& a = pass.anchors[k];
  const Anchor& b = pass.anchors[k + 1];
  const Azimuth& from = pass.back[k];
  const Azimuth& to = pass.forward[k + 1];
  Eigen::Vector3d p = a.p, q = a.q;
  double d = a.d_m;
  std::vector<Eigen::Vector3d> stations;
  for (std::size_t i = f0; i <= f1; ++i) {
    const Eigen::Vector3d qi = i < f1 ? antennaInOdom(pass, i) : b.q;
    const double di = i < f1 ? pass.dist_m[i] : b.d_m;
    p += rotZ(yawAt(from, to, 0.5 * (d + di))) * (qi - q);
    q = qi, d = di;
    stations.push_back(p);
  }
  const Eigen::Vector3d misclosure = b.p - stations.back();
  const double length = std::max(b.d_m - a.d_m, 1e-9);
  for (std::size_t i = f0; i < f1; ++i) {
    const double share = std::clamp((pass.dist_m[i] - a.d_m) / length, 0.0, 1.0);
    out[i] = lidarPose(pass, i, stations[i - f0] + share * misclosure, yawAt(from, to, pass.dist_m[i]));
  }
}

/// The paper interpolates short covers because they are straight and run at constant speed; the odometry
/// says whether this one does: its antenna track may leave the time-linear chord by at most
/// max_interpolation_deviation_m.
bool straight(const Pass& pass, std::size_t k, std::size_t f0, std::size_t f1, const OfflineSettings& s) {
  const Anchor& a = pass.anchors[k];
  const Anchor& b = pass.anchors[k + 1];
  for (std::size_t i = f0; i < f1; ++i) {
    const double f = (pass.odometry[i].stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
    if ((antennaInOdom(pass, i) - ((1.0 - f) * a.q + f * b.q)).norm() > s.max_interpolation_deviation_m) return false;
  }
  return true;
}

/// Frames before the first or after the last anchor: the odometry from that anchor.
void deadReckon(const Pass& pass, std::size_t k, const Azimuth& azimuth, std::size_t f0, std::size_t f1,
                Trajectory& out) {
  const Anchor& a = pass.anchors[k];
  for (std::size_t i = f0; i < f1; ++i)
    out[i] = lidarPose(pass, i, a.p + rotZ(azimuth.yaw_rad) * (antennaInOdom(pass, i) - a.q), azimuth.yaw_rad);
}

OfflineResult georeference(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& obs,
                           const Extrinsics& extrinsics, const OfflineSettings& s, GapRule rule) {
  checkOdometry(odometry, "offline trajectory");
  if (odometry.empty()) return {};
  OfflineResult result;
  result.rejected_fix = s.reject_wrong_fix ? rejectWrongFix(odometry, obs, extrinsics, s.wrong_fix)
                                           : std::vector<bool>(obs.size(), false);
  const Pass pass = makePass(odometry, obs, result.rejected_fix, extrinsics, s);
  const auto& anchors = pass.anchors;
  result.poses.resize(odometry.size());
  result.source.assign(odometry.size(), PoseSource::kDeadReckoning);
  auto frameAtOrAfter = [&](double t) {
    std::size_t i = frameBefore(odometry, t);
    return odometry[i].stamp_s < t ? i + 1 : i;
  };
  const std::size_t first = frameAtOrAfter(anchors.front().stamp_s);
  deadReckon(pass, 0, pass.forward.front(), 0, first, result.poses);
  for (std::size_t k = 0; k + 1 < anchors.size(); ++k) {
    const std::size_t f0 = frameAtOrAfter(anchors[k].stamp_s), f1 = frameAtOrAfter(anchors[k + 1].stamp_s);
    if (f0 >= f1) continue;
    const bool long_cover = anchors[k + 1].d_m - anchors[k].d_m >= s.long_cover_min_m;
    const bool traverse = rule == GapRule::kTraverse ||
                          (rule == GapRule::kByLength && (long_cover || !straight(pass, k, f0, f1, s)));
    if (traverse) traverseGap(pass, k, f0, f1, result.poses);
    else interpolateGap(pass, k, f0, f1, result.poses);
    const PoseSource source = anchors[k + 1].stamp_s - anchors[k].stamp_s <= 0.5 ? PoseSource::kOpenSky
                              : long_cover                                       ? PoseSource::kLongCover
                                                                                 : PoseSource::kShortCover;
    std::fill(result.source.begin() + static_cast<std::ptrdiff_t>(f0), result.source.begin() + static_cast<std::ptrdiff_t>(f1), source);
  }
  deadReckon(pass, anchors.size() - 1, pass.back.back(), frameAtOrAfter(anchors.back().stamp_s), odometry.size(),
             result.poses);
  return result;
}

}  // namespace

OfflineResult interpolateShortCovers(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                     const Extrinsics& extrinsics, const OfflineSettings& settings) {
  return georeference(odometry, observations, extrinsics, settings, GapRule::kInterpolate);
}

OfflineResult openTraverse(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                           const Extrinsics& extrinsics, const OfflineSettings& settings) {
  return georeference(odometry, observations, extrinsics, settings, GapRule::kTraverse);
}

OfflineResult paperOfflineTrajectory(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                     const Extrinsics& extrinsics, const OfflineSettings& settings) {
  return georeference(odometry, observations, extrinsics, settings, GapRule::kByLength);
}

}  // namespace rivermap::positioning
