#pragma once
// Shore corrections on board. The odometry runs in its own odom frame; the boat's map pose is
// T_map_lidar = T_map_odom * T_odom_lidar. A correction says where the LiDAR was at the scan's time, which
// lies in the past by the upload, queueing and matching delay: T_map_odom is re-solved at that time from the
// odometry history (delay compensation), so the odometry since then carries over unchanged.
// Corrections act on x, y and yaw only (the odom frame is gravity-aligned and at the water's height). One
// that disagrees with the boat's own estimate beyond both covariances is refused; one that passes is
// weighted against the boat's own covariance per axis (a Kalman update). The boat's horizontal
// and yaw uncertainty grows with the distance since its last anchor (an RTK FIX or an accepted
// correction); height and tilt are held by the water-level prior.
#include <Eigen/Geometry>
#include <deque>
#include <string>

namespace rivermap::positioning {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct MapCorrectionConfig {
  double history_s = 120.0;           ///< odometry kept for delay compensation [s]
  double anchor_sigma_m = 0.03;       ///< position sigma right after an anchor [m]
  double sigma_per_m = 0.01;          ///< growth per metre travelled since [m/m]
  double anchor_sigma_rad = 0.01;     ///< yaw sigma right after an anchor [rad] (a FIX pins position, not heading)
  double sigma_rad_per_m = 0.0002;    ///< growth per metre [rad/m]
  /// Height and tilt do not drift on water: the level prior holds them (heave, squat, +-2 deg of roll).
  double vertical_sigma_m = 0.05;
  double tilt_sigma_rad = 0.035;
  double gate_chi2 = 16.27;           ///< Mahalanobis gate over x, y, yaw (3 DoF, 99.9 %)
};

enum class CorrectionVerdict { kApplied, kRefusedDisagrees, kRefusedOutOfHistory };
const char* toString(CorrectionVerdict verdict);

class MapCorrector {
 public:
  explicit MapCorrector(const MapCorrectionConfig& config = {});

  /// One odometry pose (odom frame), in time order; also advances the travelled distance.
  void addOdometry(double stamp_s, const Eigen::Isometry3d& T_odom_lidar);
  /// An absolute fix of the pose at `stamp_s`: re-anchors the odom frame there and resets the uncertainty.
  void anchorAt(double stamp_s, const Eigen::Isometry3d& T_map_lidar);
  /// The pose at `stamp_s` is known to be right (e.g. it was seeded by RTK FIX): only the uncertainty
  /// starts again from there; the frame is left as it is.
  void resetUncertaintyAt(double stamp_s);

  Eigen::Isometry3d mapPose(const Eigen::Isometry3d& T_odom_lidar) const { return T_map_odom_ * T_odom_lidar; }
  const Eigen::Isometry3d& T_map_odom() const { return T_map_odom_; }
  /// The boat's own covariance at `stamp_s` over (x, y, z [m], rotation about the map axes [rad]); isotropic
  /// in x / y, so it is the same for any heading.
  Matrix6d covarianceAt(double stamp_s) const;

  /// Applies (or refuses) the server's pose of the LiDAR at `scan_stamp_s`. `mahalanobis2` gets the
  /// squared distance that was gated.
  CorrectionVerdict apply(double scan_stamp_s, const Eigen::Isometry3d& T_map_lidar, const Matrix6d& covariance,
                          double* mahalanobis2 = nullptr);

 private:
  struct Sample {
    double stamp_s;
    Eigen::Isometry3d T_odom_lidar;
    double distance_m;  ///< travelled since the start
  };
  bool odometryAt(double stamp_s, Eigen::Isometry3d& T_odom_lidar, double& distance_m) const;

  MapCorrectionConfig config_;
  std::deque<Sample> history_;
  Eigen::Isometry3d T_map_odom_ = Eigen::Isometry3d::Identity();
  double anchor_distance_m_ = 0.0;
};

/// a minus b as (position difference in the map frame [m], rotation vector of R_a R_b^T about the map axes
/// [rad]): the tangent-space convention of the covariances in rivermap's PoseWithCovariance.
Eigen::Matrix<double, 6, 1> poseDifference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace rivermap::positioning
