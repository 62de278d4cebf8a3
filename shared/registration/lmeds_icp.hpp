#pragma once
// Scan-to-map ICP with the least-median-of-squares criterion (method step 4): each iteration takes the
// robust scale from the median squared residual, sigma = 1.4826 (1 + 5 / (n - 6)) sqrt(med r^2)
// (Rousseeuw & Leroy), and solves with the correspondences within 2.5 sigma: no fixed distance threshold.
// Point-to-point by default, point-to-plane as an option; Gauss-Newton on SE(3) with the update in the
// sensor frame (T <- T exp(delta)).
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "shared/registration/degeneracy.hpp"
#include "shared/registration/point_map.hpp"

namespace rivermap::registration {

enum class IcpMetric { kPointToPoint, kPointToPlane };

struct IcpConfig {
  IcpMetric metric = IcpMetric::kPointToPoint;
  int max_iterations = 6;
  double convergence_m = 1e-3;        ///< stop when the update is below this (rotation scaled by 1 m)
  double inlier_sigmas = 2.5;         ///< inliers: |r| <= inlier_sigmas * robust scale
  double min_scale_m = 0.01;          ///< the robust scale never drops below the range noise floor
  bool remap_degenerate = true;       ///< hold degenerate directions at the initial guess
  /// Point-to-plane only: leave out the correspondences whose map point has no plane instead of matching
  /// them point-to-point. A scan-to-map odometry wants this: a LiDAR fires at the same azimuths every sweep,
  /// so along a wall its points land where the last sweep's did, and nearest-point pairs pull towards zero
  /// motion (the demo's monotonous bank: 1.7 m of along-bank slip in 10 s with them, 7 cm without).
  bool planes_only = false;
  /// A weak pull towards the initial guess (motion model or GNSS), per axis of the sensor frame:
  /// information [1/m^2] for x, y, z and [1/rad^2] for roll, pitch, yaw. It keeps weakly observed
  /// directions near the prior instead of letting noise walk them; 0 turns it off.
  std::array<double, 6> prior_information{6.0, 6.0, 6.0, 750.0, 750.0, 750.0};
  /// A floating boat stays near the water surface and level: when enabled, the sensor's map height is
  /// pulled to `level_height_m` and its up axis to the map's up axis (the water level comes from the
  /// manifest or the diagonal LiDAR; heave and the +-3 deg roll/pitch are what the sigmas allow).
  bool level_prior = false;
  double level_height_m = 0.0;     ///< map z of the sensor on calm water [m]
  double level_sigma_m = 0.05;     ///< heave and squat
  double level_sigma_rad = 0.035;  ///< ~2 deg of roll/pitch
  DegeneracyConfig degeneracy;
};

/// A measured level for one call (e.g. the water plane of the sweep, registration/water_plane): replaces the
/// level prior's calm water (up axis vertical, height `level_height_m`) with what was seen.
struct LevelObservation {
  Eigen::Vector3d up_sensor = Eigen::Vector3d::UnitZ();  ///< the map's up axis in the sensor frame
  double map_z_m = 0.0;     ///< the sensor's map height [m]
  double sigma_m = 0.01;
  double sigma_rad = 0.0015;
};

struct IcpResult {
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  bool converged = false;
  int iterations = 0;
  std::size_t correspondences = 0;
  std::size_t inliers = 0;
  double inlier_ratio = 0.0;   ///< inliers / source points
  double rmse_m = 0.0;         ///< of the inlier residuals
  double robust_scale_m = 0.0; ///< LMedS sigma at the last iteration
  DegeneracyReport degeneracy;
  /// What the match alone measured: the inlier normal equations over the LMedS scale squared (sensor frame,
  /// right perturbation [tx ty tz rx ry rz], m^-2 and rad^-2), without the prior towards the guess or the
  /// level. Zero along what the scan cannot see (a bare bank's direction). It treats the correspondences as
  /// independent, which they are not (one plane, many points): callers scale it (least_squares_adjustment).
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
};

/// The 1-sigma per axis [tx ty tz m, rx ry rz rad] that `information` leaves (the diagonal of its inverse);
/// an axis it does not see gets kUnseenSigma.
std::array<double, 6> marginalSigmas(const Eigen::Matrix<double, 6, 6>& information);
constexpr double kUnseenSigma = 1e3;

/// Registers `source` (sensor frame) against `map`. An empty map or source returns the initial guess
/// unchanged with converged = false.
class LmedsIcp {
 public:
  explicit LmedsIcp(const IcpConfig& config) : config_(config) {}
  /// `level`: a measured level for this call (used with or without `level_prior`); nullptr: the prior's calm water.
  IcpResult align(const std::vector<Eigen::Vector3d>& source, const PointMap& map, const Eigen::Isometry3d& initial_guess,
                  const LevelObservation* level = nullptr);
  /// Changes the settings between calls (e.g. a per-request prior) and keeps the buffers.
  void setConfig(const IcpConfig& config) { config_ = config; }
  const IcpConfig& config() const { return config_; }

 private:
  static void addLevel(const Eigen::Isometry3d& T, const LevelObservation& level, Eigen::Matrix<double, 6, 6>& H,
                       Eigen::Matrix<double, 6, 1>& b);

  IcpConfig config_;
  // Buffers kept across calls: correspondences of the current iteration.
  std::vector<Eigen::Vector3d> matched_source_, matched_point_, matched_normal_;
  std::vector<double> residuals_, squared_;
};

}  // namespace rivermap::registration
