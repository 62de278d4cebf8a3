#pragma once
// Online GNSS/SLAM seamless positioning (paper steps 1 and 2, online): an EKF over the LiDAR position p
// (map, 3) and the odom-to-map yaw theta (T_map_lidar = [Rz(theta) R_odom_lidar | p]).
//  - predict per LiDAR frame with the odometry increment, p += Rz(theta) (o_k - o_k-1); the odometry's
//    sigma grows linearly with the distance since the last GNSS update (drift is systematic) and the turn;
//  - update with GNSS antenna observations through the lever arm, weighted by their sigmas (GST or per
//    kind; FLOAT inflated), after a Mahalanobis gate that refuses a wrong FIX (or any outlier); a FIX still
//    refused reacquire_after_s after the last accepted one resets the estimate (the drift was larger than
//    modelled);
//  - start once a FIX pair gives the heading from the baseline (not while stopped or turning on the spot);
//  - report per frame the mode (FIX = outdoor, otherwise indoor), the GNSS used / refused and the innovation.
#include <optional>
#include <vector>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/heading_from_baseline.hpp"
#include "client/positioning/pose_track.hpp"
#include "shared/core/trajectory.hpp"

namespace rivermap::positioning {

struct SeamlessSettings {
  double odometry_sigma_per_m = 0.01;  ///< translation noise per metre travelled [m/m]
  double yaw_sigma_per_m = 0.001;      ///< yaw noise per metre travelled [rad/m]
  double yaw_sigma_per_rad = 0.01;     ///< yaw noise per radian turned [rad/rad]
  double min_sigma_m = 0.001;          ///< per-frame floor of the translation noise [m]
  double max_odometry_jump_m = 1.5;    ///< a step deviating more from the odometry's velocity is a jump, not applied [m]
  KindSelection kinds;                    ///< which solution kinds are used
  double float_sigma_scale = 3.0;      ///< FLOAT sigmas multiplied by this (its errors are correlated)
  double reacquire_after_s = 8.0;      ///< a FIX refused this long after the last accepted one is taken (wrong fixes last 2-6 s) [s]
  double gate_chi2 = 16.27;            ///< Mahalanobis gate (3 DoF, 99.9 %)
  double mode_timeout_s = 1.0;         ///< indoor when no FIX for this long [s]
  BaselineSettings baseline;           ///< for the initial heading
};

struct SeamlessFrameLog {
  double stamp_s = 0.0;
  bool initialized = false;
  GnssMode mode = GnssMode::kIndoor;
  int gnss_used = 0;
  int gnss_rejected = 0;       ///< refused by the gate
  double innovation_m = 0.0;   ///< norm of the last innovation this frame (used or refused), 0 without
  double mahalanobis2 = 0.0;   ///< its squared Mahalanobis distance
  double sigma_horizontal_m = 0.0;  ///< sqrt of the larger horizontal eigenvalue of P after the frame
};

class SeamlessEstimator {
 public:
  explicit SeamlessEstimator(const Extrinsics& extrinsics, const SeamlessSettings& settings = {});

  /// Queues an observation; it is used by the first frame at or after its stamp (observations must come in
  /// time order, and before that frame).
  void addGnss(const GnssObservation& observation);
  /// Predicts to this frame, applies the queued observations, returns T_map_lidar (the odometry as is
  /// until initialised) and fills lastLog(). Frames must come in time order.
  StampedPose addFrame(const OdometryFrame& frame);
  const SeamlessFrameLog& lastLog() const { return log_; }
  bool initialized() const { return initialized_; }

 private:
  void predict(const OdometryFrame& frame);
  void apply(const GnssObservation& o);
  void tryInitialize(const GnssObservation& o, const Eigen::Isometry3d& T_odom_lidar_at);
  void update(const GnssObservation& o, const Eigen::Isometry3d& T_odom_lidar_at);
  Eigen::Isometry3d odometryAt(double stamp_s) const;

  Extrinsics extrinsics_;
  SeamlessSettings settings_;
  Eigen::Vector3d v_;  ///< antenna in the LiDAR frame
  bool initialized_ = false;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  ///< [p, theta]
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  std::optional<OdometryFrame> previous_, current_;
  std::vector<GnssObservation> queue_;
  std::vector<BaselinePoint> history_;  ///< FIX points before initialisation
  double last_fix_stamp_s_ = -1e300;
  std::optional<Eigen::Vector3d> previous_velocity_;  ///< odometry velocity of the last step that was not a jump [m/s]
  double distance_since_update_m_ = 0.0;  ///< odometry travel since the last accepted FIX
  double last_accepted_fix_s_ = -1e300;
  SeamlessFrameLog log_;
};

struct SeamlessResult {
  Trajectory poses;
  std::vector<SeamlessFrameLog> log;
};

/// Replays a pass through the estimator in time order.
SeamlessResult runSeamless(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                           const Extrinsics& extrinsics, const SeamlessSettings& settings = {});

}  // namespace rivermap::positioning
