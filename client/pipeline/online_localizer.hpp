#pragma once
// The boat's localization one sweep at a time, as it runs on board: the GNSS/SLAM odometry of
// pass_odometry (sweeps bracketed by RTK FIX are seeded by the antenna through the lever arm) in its own
// odom frame, and shore corrections re-anchoring the odom frame in the map by their scan time
// (positioning/map_correction). Under a long cover the odometry drifts; each accepted correction removes
// the drift accumulated up to its scan.
#include <optional>
#include <vector>

#include "client/odometry/lidar_odometry.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/map_correction.hpp"

namespace rivermap::pipeline {

struct OnlineLocalizerConfig {
  PassOdometryConfig pass;                    ///< odometry, LiDAR, GNSS blend, level prior (mode: GNSS/SLAM)
  positioning::MapCorrectionConfig correction;
};

struct OnlineStep {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();
  bool seeded_by_gnss = false;
  bool float_guarded = false;  ///< matched again from the RTK FLOAT position (pass_odometry's FLOAT guard)
  bool fix_refused = false;    ///< the wrong-FIX gate refused the FIX of this sweep (positioning/fix_gate)
  odometry::FrameEstimate estimate;
};

class OnlineLocalizer {
 public:
  /// Reads the pass's GNSS log and finds the start (the first FIX baseline); throws InputError without one.
  OnlineLocalizer(const dataset::PassDataset& pass, const OnlineLocalizerConfig& config);

  std::size_t firstFrame() const { return first_frame_; }
  /// One sweep, in time order.
  OnlineStep step(const io::LidarCloud& cloud, double stamp_s);
  /// The deskewed sweep of the last step (sensor frame at the sweep stamp): what is uploaded.
  const std::vector<Eigen::Vector3d>& lastDeskewed() const { return odometry_.lastDeskewed(); }

  positioning::MapCorrector& corrector() { return corrector_; }
  const positioning::MapCorrector& corrector() const { return corrector_; }
  /// The boat's covariance now (grows since the last FIX or accepted correction).
  positioning::Matrix6d covarianceAt(double stamp_s) const { return corrector_.covarianceAt(stamp_s); }
  /// Whether the last sweep was seeded by RTK FIX (outdoor mode).
  bool outdoor() const { return last_outdoor_; }

 private:
  OnlineLocalizerConfig config_;
  positioning::Extrinsics extrinsics_;
  std::vector<positioning::GnssObservation> gnss_;
  odometry::LidarOdometry odometry_;
  positioning::MapCorrector corrector_;
  positioning::GnssReanchoring reanchoring_;
  positioning::FixGate fix_gate_;
  std::size_t first_frame_ = 0;
  std::optional<Eigen::Isometry3d> previous_odom_;  ///< T_odom_lidar of the last sweep
  bool last_outdoor_ = false;
};

}  // namespace rivermap::pipeline
