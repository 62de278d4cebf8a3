#pragma once
// Beyond the paper: a least-squares adjustment of the whole pass. Unknowns per node (every frame, or every
// keyframe_every-th frame): the LiDAR position p (map, 3) and the odom-to-map yaw theta, so that
// T_map_lidar = [Rz(theta) R_odom_lidar | p] (4 DoF; roll and pitch stay the odometry's, which is taken as
// gravity-aligned). Constraints:
//  - odometry between consecutive nodes: the relative translation in the first node's LiDAR frame and the
//    relative yaw, r = [R_odom_i^T Rz(-theta_i)(p_j - p_i) - t_ij ; theta_j - theta_i], with the odometry's
//    information (sigmas per metre and per radian, the scan matching's own per-edge covariance added where
//    given, marginalised to these 4 components), under a robust loss so that a slipped match is let go;
//  - GNSS antenna observations through the lever arm, r = p_k + Rz(theta_k) R_odom_k v_k - z, whitened by
//    their sigmas (FIX and FLOAT by default, FLOAT down-weighted), under a robust loss so that a wrong FIX
//    cannot pull the solution (iteratively reweighted);
//  - a weak prior on the first node (gauge when GNSS is scarce);
//  - optionally (default) two pass-wide unknowns for the odometry's systematic drift, a scale error and a
//    yaw drift per metre, with priors: without the scale the random-walk weights would let the adjustment
//    bend the yaw to absorb a scale error (seen on the tiny pass: 0.57 m vs 0.07 m). The yaw drift is held
//    at zero by default (see yaw_bias_sigma_rad_per_m).
// Solved by Gauss-Newton on the sparse normal equations (Eigen SimplicialLDLT), started from the paper's
// offline trajectory; when that lets an odometry edge go (a slipped match), the wrong-FIX rejection is run
// again with the odometry broken there, and the pass adjusted once more. Frames between keyframes get the
// odometry with the correction interpolated.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "client/positioning/offline_trajectory.hpp"

namespace rivermap::positioning {

enum class RobustLoss { kNone, kHuber, kCauchy };

/// The scan matching's own covariance of the odometry edge from frame i to frame i+1, added to the settings'
/// sigmas' (which model the drift per metre the matches share, and stay the floor where the match is sharp):
/// a 6x6 matrix over the relative pose in the frame-i LiDAR frame, ordered [tx ty tz rx ry rz]; nullopt for
/// the settings' sigmas alone (match_edge_covariance.hpp).
using EdgeCovariance = std::function<std::optional<Eigen::Matrix<double, 6, 6>>(std::size_t i)>;

struct LeastSquaresSettings {
  std::size_t keyframe_every = 1;         ///< nodes every N frames (1: every frame)
  // The scan matching's heading is good (the banks show it); its height and tilt are measured every sweep on
  // the water (registration/water_plane); its translation is worse, most of all along a monotonous river.
  // Before the water plane the odometry slipped along the banks and the translation edges were 0.2 m/m
  // (a misclosure spread along the track as the compass rule does, instead of bending the heading). Since,
  // they are tighter, which also carries the FIX track's direction into the heading, and the vertical ones
  // keep GNSS's vertical noise out. Measured on tiny and demo (docs/odometry.md, "The water plane").
  double odometry_sigma_per_m = 0.05;     ///< horizontal translation 1-sigma per metre travelled [m/m]
  double vertical_sigma_per_m = 0.005;    ///< vertical [m/m]
  double yaw_sigma_per_m = 0.001;         ///< yaw 1-sigma per metre travelled [rad/m] (lets the long cover's heading drift out)
  double yaw_sigma_per_rad = 0.01;        ///< yaw 1-sigma per radian turned [rad/rad]
  double min_sigma_m = 0.002;             ///< floor of the translation sigma of an edge [m]
  double min_sigma_rad = 0.0002;          ///< floor of the yaw sigma of an edge [rad]
  /// Optional per-edge covariance of the matches (added to the sigmas'): an edge whose match did not see an
  /// axis (a bare bank) takes the misclosure along it, instead of every edge of the stretch alike.
  EdgeCovariance edge_covariance;
  bool estimate_odometry_bias = true;     ///< two more unknowns: odometry scale error and yaw drift per metre
  double scale_bias_sigma = 0.05;         ///< prior 1-sigma of the scale error [-]
  /// Prior 1-sigma of the pass-wide yaw drift [rad/m]; 0 holds it at zero (the default). The scan matching's
  /// heading drifts where GNSS is out (demo: about 1.9e-5 rad/m under the expressway), but one rate for the whole
  /// pass also turns the FIX-pinned stretches, and the random walk then fights it there: on demo, with the
  /// wrong-FIX gate, the long cover measured 0.078-0.097 m with it (sigma 0.005) and 0.046-0.049 m without,
  /// over three sampling seeds; tiny's long cover went 0.086 -> 0.106 m.
  double yaw_bias_sigma_rad_per_m = 0.0;
  KindSelection kinds;                    ///< which solution kinds are used
  /// FLOAT sigmas multiplied by this. Against the loose odometry edges above, FLOAT at x3 pulled the
  /// adjustment by its own 0.25 m errors near every cover (tiny: 0.18 m across the track at a FLOAT stretch
  /// where the paper's method, which ignores FLOAT, was 0.05 m off); at x10 it still holds a slipping
  /// odometry. Measured 2026-12-17: tiny 0.083 -> 0.051 m overall, demo 0.047 -> 0.041 m (three seeds).
  double float_sigma_scale = 10.0;
  bool exclude_rejected_fix = true;       ///< leave out the FIX epochs rejectWrongFix flags
  RobustLoss loss = RobustLoss::kCauchy;
  double loss_scale = 3.0;                ///< on the whitened residual norm (sigmas)
  /// The odometry edges under a robust loss of their own, so that one slipped match (a sweep that turned
  /// 12 deg in open sky on canal) is let go instead of turning the trajectory after it, and the FIX around it
  /// is believed. The scale sits well above the whitened residuals of a drifting but sound odometry (below
  /// 1 sigma with the sigmas above, even under an 870 m cover).
  RobustLoss odometry_loss = RobustLoss::kCauchy;
  double odometry_loss_scale = 5.0;       ///< on the whitened odometry residual norm (sigmas)
  double slip_weight = 0.1;               ///< an odometry edge whose final weight is below this slipped
  int max_iterations = 15;
  double tolerance_m = 1e-4;              ///< stop when no unknown moves more than this [m] / [rad]
  OfflineSettings initial;                ///< for the starting trajectory (paperOfflineTrajectory)
};

struct LeastSquaresResult {
  Trajectory poses;                  ///< T_map_lidar per odometry frame
  std::vector<double> gnss_weight;   ///< per observation: the final robust weight (0 unused or excluded)
  std::vector<bool> rejected_fix;    ///< per observation, from rejectWrongFix
  std::vector<double> odometry_weight;  ///< per node edge (node k to k+1): the final robust weight
  /// Where a first adjustment found the odometry slipped (first sweep of the edge): the FIX were then judged
  /// again with the odometry broken there and the pass adjusted a second time. Empty: one adjustment.
  std::vector<double> slips_s;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  ///< robust cost, half the sum of rho(whitened^2)
  std::size_t nodes = 0, gnss_used = 0;
  double scale_bias = 0.0;          ///< estimated: the odometry is (1 + scale_bias) too long
  double yaw_bias_rad_per_m = 0.0;  ///< estimated: the odom-to-map yaw changes by this per metre [rad/m]
};

/// Throws InputError for a non-increasing odometry or too few FIX epochs to start from.
LeastSquaresResult adjustLeastSquares(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                      const Extrinsics& extrinsics, const LeastSquaresSettings& settings = {});

}  // namespace rivermap::positioning
