#pragma once
// Wrong-FIX rejection: an RTK fix with a wrong integer ambiguity reports FIX sigmas but sits 0.3-1 m off.
// It shows as a jump against the odometry when it starts and when it ends; in between it is consistent with
// itself. So FIX epochs are cut into runs that move with the odometry, the runs are chained by the odometry
// across short gaps (never across a known slip of the odometry), and in each chain the runs whose offset disagrees with the best-supported one are wrong.
#include <vector>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"

namespace rivermap::positioning {

struct WrongFixSettings {
  double k_sigma = 4.0;                  ///< a step beyond k sigma is a jump
  double min_jump_horizontal_m = 0.10;   ///< floor of the horizontal jump threshold [m]
  double min_jump_vertical_m = 0.20;     ///< floor of the vertical jump threshold [m]
  double odometry_sigma_per_m = 0.01;    ///< odometry error growth per metre travelled [m/m]
  double max_run_gap_s = 1.0;            ///< a run continues only over epochs this close [s]
  double max_link_drift_m = 0.15;        ///< runs are chained across a gap while k sigma of odometry drift stays below [m]
  double yaw_window_m = 30.0;            ///< baselines up to this long give the local odom-to-map yaw [m]
  double min_yaw_baseline_m = 5.0;       ///< shortest baseline used for that yaw [m]
  /// Stamps of sweeps whose match slipped (found by the least squares, which lets their edges go): the
  /// odometry cannot tell a jump across them, so no run, chain or yaw baseline spans one. Without this a
  /// slip judged every FIX after it wrong (canal: a 12 deg turn in one sweep, 14 s of good FIX refused).
  std::vector<double> odometry_breaks_s;
};

/// One flag per observation: true for a FIX that disagrees with the odometry (never for other kinds).
/// A chain that is wrong for longer than it is right (a wrong fix right after a long outage that lasts
/// longer than the good fixes after it) cannot be told apart and keeps the majority.
std::vector<bool> rejectWrongFix(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                 const Extrinsics& extrinsics, const WrongFixSettings& settings = {});

}  // namespace rivermap::positioning
