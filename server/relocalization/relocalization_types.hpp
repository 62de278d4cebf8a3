#pragma once
// What a relocalization is asked and what it answers. Covariances are 6x6 over (x, y, z [m], roll, pitch,
// yaw [rad]) of the pose's tangent space as rivermap's PoseWithCovariance (idl/rivermap/common.idl) carries
// it: a position error in the map frame and a small rotation about the map axes at the sensor
// (T = (exp(w) R, t + v)), so a GNSS sigma east / north goes straight into x / y.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace rivermap::relocalization {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

enum class RelocalizationStatus {
  kOk,          ///< the map-matched pose
  kDegenerate,  ///< matched, but an axis the scan cannot see is not pinned by the prior either (see degenerate)
  kNoMap,       ///< no tile near the prior, or the scan overlaps the map too little there
  kFailed,      ///< empty or invalid input, a poor match or an ambiguous one: nothing trustworthy
};
const char* toString(RelocalizationStatus status);

struct RelocalizationRequest {
  std::vector<Eigen::Vector3d> scan_sensor;  ///< downsampled scan, sensor frame; NaN / inf points are counted and skipped
  Eigen::Isometry3d T_map_sensor_prior = Eigen::Isometry3d::Identity();
  Matrix6d prior_covariance = Matrix6d::Identity();  ///< of the prior (convention above)
  double stamp_s = 0.0;                              ///< scan time, echoed
};

struct RelocalizationTimings {
  double coarse_ms = 0.0;  ///< branch and bound (0 when the prior was good enough to skip it)
  double fine_ms = 0.0;    ///< ICP and the final evaluation
  double total_ms = 0.0;   ///< everything, tile lookup and scan selection included
};

struct RelocalizationResult {
  RelocalizationStatus status = RelocalizationStatus::kFailed;
  std::string reason;  ///< why, for every status but ok (for ok: a one-line summary)
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  Matrix6d covariance = Matrix6d::Identity();  ///< registration information combined with the prior's
  double fitness_m = 0.0;     ///< RMS of the inlier residuals (point-to-plane where the map is planar)
  double inlier_ratio = 0.0;  ///< inliers / fine-stage scan points
  std::array<bool, 6> degenerate{};  ///< x, y, z, roll, pitch, yaw of the sensor frame: unobservable from the scan
  RelocalizationTimings timings;

  // Diagnostics.
  std::size_t input_points = 0, invalid_points = 0;  ///< in the request; NaN / inf / out-of-range ones
  std::size_t band_points = 0;                       ///< valid points in the map's height band at the prior
  std::size_t coarse_points = 0, fine_points = 0, inliers = 0;
  std::size_t tiles = 0;                             ///< tiles the search used
  bool coarse_used = false;
  std::size_t coarse_yaw_steps = 0, coarse_nodes = 0;  ///< yaws of the window, branch-and-bound nodes scored
  double coarse_score = 0.0;        ///< best coarse peak, mean likelihood 0..1 (at the prior when not used)
  double second_peak_ratio = 0.0;   ///< best distinct peak / best (0 when none above the search floor)
  Eigen::Vector3d second_peak = Eigen::Vector3d::Zero();  ///< its x, y, yaw
  Eigen::Vector3d coarse_peak = Eigen::Vector3d::Zero();  ///< x, y, yaw of the best coarse peak
  int icp_iterations = 0;
  double cost = 0.0;              ///< robust cost at the pose, points' worth (tau^2 units)
  double evidence = 0.0;          ///< rise of the cost beside its minimum along the weakest direction (same units)
  double valley_second_gap = 0.0; ///< a second minimum along it costs this much more (inf: none)
  double profile_shift_m = 0.0;   ///< how far the profile moved the ICP's answer along that direction
};

}  // namespace rivermap::relocalization
