#pragma once
// GNSS/SLAM after a cover: while GNSS is out the odometry drifts (metres and tenths of a degree after the
// expressway). Pulling the sweeps back onto the first FIX after the gap would bend the local map across the
// drift and put the pull into the scan matching's increments, which the offline adjustment takes for motion.
// Instead the odometry stays in its own rigid odom frame and T_map_odom absorbs the drift:
//  1. at the first FIX after the gap, in x and y (that sweep is matched on the motion model);
//  2. while the FIX track since then is settling (shorter than settle_baseline_m and max_settle_s), the FIX
//     still seeds the scan matching (and holds what the sweep cannot see) but does not pull the matched pose;
//     the odom and FIX positions are collected;
//  3. then a 2D fit of the odom track onto the FIX track gives x, y and yaw, and seeding resumes, pulling only
//     against the odometry's small errors as before the gap. A FIX run that ends while settling is fitted
//     with what it has when it spans at least min_baseline_m.
// While settling, refined() gives the fit of the track so far once it spans refine_from_m: the pose to report
// (the start's heading is a course from a 2 m baseline, a degree or more off; a crabbing boat's by degrees).
// It does not seed: rotating the seeds while the track grows bends the odom track towards each intermediate
// fit, and the settled fit then confirms its own early error (measured: 0.13 -> 0.32 deg on a start).
#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace rivermap::positioning {

struct ReanchorSettings {
  double after_gap_s = 1.0;          ///< a FIX after a gap longer than this re-anchors the odom frame [s]
  double min_baseline_m = 5.0;       ///< shortest FIX track that gives the yaw [m]
  /// FIX track collected before the fit and pulling again [m]. Longer is not better: the unpulled scan
  /// matching errs in translation over it (demo: 15 m gave 0.07-0.10 deg median heading error in the open,
  /// 8 m 0.05-0.06 deg, and the map's median distance to the true surfaces 4.6 cm against 2.6 cm).
  double settle_baseline_m = 8.0;
  double max_settle_s = 6.0;         ///< or this long: the scan matching alone may slip in a monotonous stretch [s]
  double refine_from_m = 2.0;        ///< FIX track from which refined() reports a fit while settling [m]
};

enum class FixUse { kSeed, kReanchor, kSettle };

class GnssReanchoring {
 public:
  explicit GnssReanchoring(const ReanchorSettings& settings = {}) : settings_(settings) {}

  /// The odometry starts at a FIX pose (position and baseline heading) at `stamp_s`, odom position
  /// `p_odom_lidar` (the odom frame is the map frame then): settling from there, as after a gap. The first
  /// FIX epochs' baseline gives the heading to a few tenths of a degree, and the local map built in it kept
  /// that error for tens of seconds (demo survey: 0.45-0.56 deg over the first 20 s); the fit over the first
  /// settle_baseline_m of track replaces it.
  void start(double stamp_s, const Eigen::Vector3d& p_odom_lidar);
  /// What a sweep at `stamp_s` with a FIX-derived position does with it.
  FixUse use(double stamp_s) const;

  /// kReanchor: T_map_odom that puts the odom position on the FIX-derived position (x, y only; the water-level
  /// prior holds the height), keeping the rotation of `T_map_odom`.
  Eigen::Isometry3d reanchor(double stamp_s, const Eigen::Vector3d& p_map_lidar, const Eigen::Vector3d& p_odom_lidar,
                             const Eigen::Isometry3d& T_map_odom);
  /// kSettle: collects the pair; returns the fitted T_map_odom (x, y, yaw) once the track has settled.
  std::optional<Eigen::Isometry3d> settle(double stamp_s, const Eigen::Vector3d& p_map_lidar,
                                          const Eigen::Vector3d& p_odom_lidar, const Eigen::Isometry3d& T_map_odom);
  /// While settling: T_map_odom from the track so far, once it spans refine_from_m (for the reported pose,
  /// not for seeding); nullopt otherwise.
  std::optional<Eigen::Isometry3d> refined(const Eigen::Isometry3d& T_map_odom) const;
  /// kSeed: the sweep was seeded; it was decided at `p_odom_lidar`.
  void seeded(double stamp_s, const Eigen::Vector3d& p_odom_lidar) {
    last_fix_s_ = stamp_s;
    last_fix_odom_ = p_odom_lidar;
  }
  /// Where (odom frame) the last sweep with a FIX was decided: the odometry's drift since grows with the
  /// distance from there.
  const Eigen::Vector3d& lastFixOdomPosition() const { return last_fix_odom_; }
  /// A sweep without FIX: ends a settling track, fitted if it spans min_baseline_m.
  std::optional<Eigen::Isometry3d> withoutFix(const Eigen::Isometry3d& T_map_odom);

 private:
  struct Pair {
    Eigen::Vector2d map, odom;
  };
  Eigen::Isometry3d fit(const Eigen::Isometry3d& T_map_odom) const;
  /// A new FIX track from this pair on: collected, not pulled, until it settles.
  void beginSettling(double stamp_s, const Eigen::Vector3d& p_map_lidar, const Eigen::Vector3d& p_odom_lidar);

  ReanchorSettings settings_;
  double last_fix_s_ = -1e300;
  Eigen::Vector3d last_fix_odom_ = Eigen::Vector3d::Zero();
  bool settling_ = false;
  std::vector<Pair> track_;  ///< since the last re-anchor (cleared, not freed: no allocation once grown)
  double track_length_m_ = 0.0;  ///< of the FIX track [m]
  double settle_start_s_ = 0.0;
};

}  // namespace rivermap::positioning
