#include "client/positioning/wrong_fix_rejection.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::positioning {
namespace {

/// A FIX epoch seen from both sides: the GNSS antenna position and the odometry's at the same stamp.
struct FixPoint {
  std::size_t obs = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< map
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< odom
  double d_m = 0.0;                              ///< travelled distance
  double yaw_map_odom_rad = 0.0;
  std::size_t segment = 0;                       ///< odometry segment: known slips before this point
};

std::vector<FixPoint> fixPoints(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& obs,
                                const Extrinsics& extrinsics, std::vector<double> breaks_s) {
  std::sort(breaks_s.begin(), breaks_s.end());
  const std::vector<double> dist = travelledDistance_m(odometry);
  const Eigen::Vector3d v = extrinsics.antennaInLidar_m();
  std::vector<FixPoint> points;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double t = obs[i].stamp_s;
    if (!obs[i].isFix() || t < odometry.front().stamp_s || t > odometry.back().stamp_s) continue;
    const auto segment = static_cast<std::size_t>(std::lower_bound(breaks_s.begin(), breaks_s.end(), t) - breaks_s.begin());
    points.push_back({i, obs[i].p_map_antenna, odometryPoseAt(odometry, t) * v, distanceAt_m(odometry, dist, t), 0.0, segment});
  }
  return points;
}

double angleOf(const Eigen::Vector3d& a) { return std::atan2(a.y(), a.x()); }

/// The odom-to-map yaw around each point: the median over baselines to its neighbours of the angle between
/// the GNSS and the odometry baseline; a median, so that the wrong fixes among them do not move it.
void localYaws(std::vector<FixPoint>& pts, const WrongFixSettings& s) {
  double last = 0.0;
  for (std::size_t j = 0; j < pts.size(); ++j) {
    std::vector<double> diffs;
    const auto first = std::lower_bound(pts.begin(), pts.end(), pts[j].d_m - s.yaw_window_m,
                                        [](const FixPoint& p, double d) { return p.d_m < d; });
    for (auto k = static_cast<std::size_t>(first - pts.begin()); k < pts.size(); ++k) {
      const double dd = std::abs(pts[k].d_m - pts[j].d_m);
      if (pts[k].d_m - pts[j].d_m > s.yaw_window_m) break;
      if (dd < s.min_yaw_baseline_m || pts[k].segment != pts[j].segment) continue;
      diffs.push_back(angleOf(pts[k].p - pts[j].p) - angleOf(pts[k].q - pts[j].q));
    }
    if (!diffs.empty()) {
      const double ref = diffs.front();
      for (double& a : diffs) a = ref + wrapAngle(a - ref);
      std::nth_element(diffs.begin(), diffs.begin() + diffs.size() / 2, diffs.end());
      last = diffs[diffs.size() / 2];
    }
    pts[j].yaw_map_odom_rad = last;
  }
}

/// GNSS displacement minus odometry displacement from a to b, in the map frame.
Eigen::Vector3d mismatch(const FixPoint& a, const FixPoint& b) {
  const double yaw = a.yaw_map_odom_rad + 0.5 * wrapAngle(b.yaw_map_odom_rad - a.yaw_map_odom_rad);
  return (b.p - a.p) - rotZ(yaw) * (b.q - a.q);
}

struct Thresholds {
  double horizontal_m, vertical_m;
};

Thresholds thresholds(const GnssObservation& a, const GnssObservation& b, double travelled_m, const WrongFixSettings& s) {
  const double odo = s.odometry_sigma_per_m * travelled_m;
  return {std::max(s.min_jump_horizontal_m, s.k_sigma * std::sqrt(a.sigma_horizontal_m * a.sigma_horizontal_m +
                                                                  b.sigma_horizontal_m * b.sigma_horizontal_m + odo * odo)),
          std::max(s.min_jump_vertical_m, s.k_sigma * std::sqrt(a.sigma_vertical_m * a.sigma_vertical_m +
                                                                b.sigma_vertical_m * b.sigma_vertical_m + odo * odo))};
}

bool within(const Eigen::Vector3d& e, const Thresholds& t) {
  return e.head<2>().norm() <= t.horizontal_m && std::abs(e.z()) <= t.vertical_m;
}

/// A run of FIX points that move with the odometry, and its offset against the first run of its chain.
struct Run {
  std::size_t begin = 0, end = 0;  ///< [begin, end) in the points
  std::size_t chain = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

}  // namespace

std::vector<bool> rejectWrongFix(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                 const Extrinsics& extrinsics, const WrongFixSettings& settings) {
  std::vector<bool> flags(observations.size(), false);
  if (odometry.size() < 2) return flags;
  std::vector<FixPoint> pts = fixPoints(odometry, observations, extrinsics, settings.odometry_breaks_s);
  if (pts.size() < 2) return flags;
  localYaws(pts, settings);

  // Runs: consecutive points whose step agrees with the odometry's; chains: runs linked across short gaps.
  std::vector<Run> runs{{0, 1, 0, Eigen::Vector3d::Zero()}};
  for (std::size_t j = 1; j < pts.size(); ++j) {
    const FixPoint& a = pts[j - 1];
    const FixPoint& b = pts[j];
    const GnssObservation& oa = observations[a.obs];
    const GnssObservation& ob = observations[b.obs];
    const Eigen::Vector3d e = mismatch(a, b);
    const Thresholds t = thresholds(oa, ob, b.d_m - a.d_m, settings);
    // Across a gap the odometry can still tell a jump only while its own drift stays small.
    const double drift_m = settings.k_sigma * settings.odometry_sigma_per_m * (b.d_m - a.d_m);
    const bool linked = drift_m <= settings.max_link_drift_m && a.segment == b.segment;
    if (linked && within(e, t) && ob.stamp_s - oa.stamp_s <= settings.max_run_gap_s) {
      runs.back().end = j + 1;
      continue;
    }
    Run next{j, j + 1, linked ? runs.back().chain : runs.back().chain + 1, Eigen::Vector3d::Zero()};
    if (linked) next.offset = runs.back().offset + e;  // the jump, accumulated from the chain's first run
    runs.push_back(next);
  }

  // In each chain, the offset shared by the most points is the right one; runs off it are wrong fixes.
  const Thresholds tol = thresholds(observations[pts[0].obs], observations[pts[0].obs], 0.0, settings);
  std::vector<std::size_t> support(runs.size(), 0);
  std::vector<std::size_t> best(runs.back().chain + 1, 0);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (const Run& o : runs)
      if (o.chain == runs[r].chain && within(o.offset - runs[r].offset, tol)) support[r] += o.end - o.begin;
    best[runs[r].chain] = std::max(best[runs[r].chain], support[r]);
  }
  for (const Run& r : runs) {
    bool agrees = false;
    for (std::size_t o = 0; o < runs.size() && !agrees; ++o)
      agrees = runs[o].chain == r.chain && support[o] == best[r.chain] && within(runs[o].offset - r.offset, tol);
    if (!agrees)
      for (std::size_t j = r.begin; j < r.end; ++j) flags[pts[j].obs] = true;
  }
  return flags;
}

}  // namespace rivermap::positioning
