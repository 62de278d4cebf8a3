#pragma once
// The boat's localization one sweep at a time, as it runs on board: the GNSS/SLAM odometry of
// pass_odometry (sweeps with RTK FIX are seeded by the antenna through the lever arm) in its own odom frame,
// and shore corrections re-anchoring the odom frame in the map by their scan time
// (positioning/map_correction). Under a long cover the odometry drifts; each accepted correction removes
// the drift accumulated up to its scan.
//
// Strictly causal: GNSS epochs are added as they arrive, and a sweep uses only those stamped up to its last
// firing (a sweep's FIX position is interpolated between the epochs around it when both are there, else
// extrapolated from the last two, at most SeedSettings::max_extrapolation_s). It never waits for an epoch: the
// latency it adds is the sweep's own processing. Until a FIX baseline gives a heading, sweeps are not placed.
#include <optional>
#include <vector>

#include "client/odometry/lidar_odometry.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/map_correction.hpp"

namespace rivermap::pipeline {

/// What the localization needs to know of the boat: its odometry LiDAR and GNSS antenna, the sweep rate and
/// the map height of the water it floats on (a pass manifest, or a boat's configuration).
struct BoatSetup {
  positioning::Extrinsics extrinsics;
  double lidar_rate_hz = 10.0;
  double water_level_m = 0.0;
};
/// The setup of the pass's LiDAR `lidar` (the manifest's mountings and water level).
BoatSetup boatSetupOf(const dataset::PassDataset& pass, const std::string& lidar);

struct OnlineLocalizerConfig {
  PassOdometryConfig pass;                    ///< odometry, LiDAR, GNSS blend, level prior (mode: GNSS/SLAM)
  positioning::MapCorrectionConfig correction;
  double gnss_history_s = 60.0;               ///< received epochs kept [s]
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
  OnlineLocalizer(const BoatSetup& setup, const OnlineLocalizerConfig& config);

  /// A GNSS epoch as received, in time order.
  void addGnss(const positioning::GnssObservation& observation);
  /// One sweep, in time order; nullopt while the boat still waits for a FIX baseline to start from.
  std::optional<OnlineStep> step(const io::LidarCloud& cloud, double stamp_s);
  bool started() const { return started_; }
  /// The LiDAR was silent for a while: the odometry's next guess is searched for (LidarOdometry::loseMotion).
  void lidarGap() { odometry_.loseMotion(); }
  /// The deskewed sweep of the last step (sensor frame at the sweep stamp): what is uploaded.
  const std::vector<Eigen::Vector3d>& lastDeskewed() const { return odometry_.lastDeskewed(); }

  positioning::MapCorrector& corrector() { return corrector_; }
  const positioning::MapCorrector& corrector() const { return corrector_; }
  /// The boat's covariance now (grows since the last FIX or accepted correction).
  positioning::Matrix6d covarianceAt(double stamp_s) const { return corrector_.covarianceAt(stamp_s); }
  /// Whether the last sweep was seeded by RTK FIX (outdoor mode).
  bool outdoor() const { return last_outdoor_; }
  /// The newest received epoch, if any.
  const positioning::GnssObservation* lastGnss() const { return gnss_.empty() ? nullptr : &gnss_.back(); }

 private:
  bool tryStart(double stamp_s);

  OnlineLocalizerConfig config_;
  BoatSetup setup_;
  std::vector<positioning::GnssObservation> gnss_;  ///< received, the last gnss_history_s
  odometry::LidarOdometry odometry_;
  positioning::MapCorrector corrector_;
  positioning::GnssReanchoring reanchoring_;
  positioning::FixGate fix_gate_;
  bool started_ = false;
  std::optional<Eigen::Isometry3d> previous_odom_;  ///< T_odom_lidar of the last sweep
  bool last_outdoor_ = false;
};

/// A recorded pass through `localizer` as the boat would have lived it: before each sweep, the epochs of the
/// pass's GNSS log stamped up to the sweep's last firing. Sweeps from `first_frame`, `max_frames` of them (0:
/// to the end); `on_step` gets every placed sweep with its frame index.
void replayPass(const dataset::PassDataset& pass, const std::string& lidar, OnlineLocalizer& localizer,
                std::size_t first_frame, std::size_t max_frames,
                const std::function<void(std::size_t frame, const OnlineStep& step)>& on_step);

}  // namespace rivermap::pipeline
