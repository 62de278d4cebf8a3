#include "client/positioning/gnss_seed.hpp"

#include <algorithm>

#include "client/positioning/heading_from_baseline.hpp"

namespace rivermap::positioning {

namespace {

/// The two epochs bracketing `stamp_s` within max_epoch_gap_s, or nullptr; past the newest epoch, the last two
/// when they end within max_extrapolation_s of the stamp.
std::pair<const GnssObservation*, const GnssObservation*> bracketing(const std::vector<GnssObservation>& observations,
                                                                     double stamp_s, const SeedSettings& settings) {
  auto after = std::lower_bound(observations.begin(), observations.end(), stamp_s,
                                [](const GnssObservation& o, double t) { return o.stamp_s < t; });
  if (after == observations.end() && observations.size() >= 2 &&
      stamp_s - observations.back().stamp_s <= settings.max_extrapolation_s)
    after = std::prev(observations.end());
  if (after == observations.end() || after == observations.begin()) return {nullptr, nullptr};
  const GnssObservation& a = *std::prev(after);
  const GnssObservation& b = *after;
  if (b.stamp_s - a.stamp_s > settings.max_epoch_gap_s) return {nullptr, nullptr};
  return {&a, &b};
}

Eigen::Vector3d lidarBetween(const GnssObservation& a, const GnssObservation& b, double stamp_s,
                             const Eigen::Matrix3d& R_map_lidar, const Extrinsics& extrinsics) {
  const double u = (stamp_s - a.stamp_s) / (b.stamp_s - a.stamp_s);
  const Eigen::Vector3d p_map_antenna = a.p_map_antenna + u * (b.p_map_antenna - a.p_map_antenna);
  return p_map_antenna - R_map_lidar * extrinsics.antennaInLidar_m();
}

}  // namespace

std::optional<Eigen::Vector3d> lidarPositionFromFix(const std::vector<GnssObservation>& observations, double stamp_s,
                                                    const Eigen::Matrix3d& R_map_lidar, const Extrinsics& extrinsics,
                                                    const SeedSettings& settings) {
  const auto [a, b] = bracketing(observations, stamp_s, settings);
  if (!a || !a->isFix() || !b->isFix()) return std::nullopt;
  return lidarBetween(*a, *b, stamp_s, R_map_lidar, extrinsics);
}

std::optional<FloatPosition> lidarPositionFromFloat(const std::vector<GnssObservation>& observations, double stamp_s,
                                                    const Eigen::Matrix3d& R_map_lidar, const Extrinsics& extrinsics,
                                                    const SeedSettings& settings) {
  const auto [a, b] = bracketing(observations, stamp_s, settings);
  const auto rtk = [](const GnssObservation& o) { return o.isFix() || o.kind == nmea::SolutionKind::kRtkFloat; };
  if (!a || !rtk(*a) || !rtk(*b) || (a->isFix() && b->isFix())) return std::nullopt;
  return FloatPosition{lidarBetween(*a, *b, stamp_s, R_map_lidar, extrinsics),
                       std::max(a->sigma_horizontal_m, b->sigma_horizontal_m)};
}

std::optional<Eigen::Isometry3d> startPoseFromFix(const std::vector<GnssObservation>& observations,
                                                  const Extrinsics& extrinsics, double* stamp_s, double not_before_s,
                                                  bool latest) {
  std::optional<Eigen::Isometry3d> found;
  std::vector<BaselinePoint> history;
  for (const auto& o : observations) {
    if (o.stamp_s < not_before_s) continue;
    if (!o.isFix()) {
      history.clear();  // a baseline across a cover would mix two stretches of river
      continue;
    }
    history.push_back({o.stamp_s, o.p_map_antenna, o.sigma_horizontal_m, o.speed_mps, std::nullopt});
    const BaselineHeading heading = latestBaselineHeading(history);
    if (!heading.valid) continue;
    if (stamp_s) *stamp_s = o.stamp_s;
    found = initialLidarPose(o.p_map_antenna, heading.heading_rad, extrinsics.T_body_antenna, extrinsics.T_body_lidar);
    if (!latest) break;
  }
  return found;
}

}  // namespace rivermap::positioning
