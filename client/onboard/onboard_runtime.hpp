#pragma once
// The boat's onboard loop, whatever feeds it (recorded_pass_source or live_sensor_source): GNSS epochs and
// sweeps of the odometry LiDAR go through the online localizer (GNSS/SLAM, strictly causal); every placed
// sweep is logged and handed to the pose outputs (DDS BoatPose, NMEA); every N-th is uploaded to the shore;
// corrections are applied by their scan time; map tiles are fetched around the boat; the status goes out
// once a second with the sensor faults: a silent LiDAR (GNSS alone then places the boat, degraded), silent
// GNSS (odometry and corrections), both (lost), clock jumps, dropped sweeps, packet loss.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "client/link/shore_link.hpp"
#include "client/link/tile_cache.hpp"
#include "client/onboard/boat_pose.hpp"
#include "client/onboard/latency_histogram.hpp"
#include "client/onboard/run_logs.hpp"
#include "client/onboard/sensor_source.hpp"
#include "client/pipeline/online_localizer.hpp"
#include "shared/geo/map_projection.hpp"

namespace rivermap::onboard {

struct RuntimeConfig {
  pipeline::OnlineLocalizerConfig localizer;  ///< its pass.lidar is the odometry LiDAR
  std::size_t upload_every = 100;   ///< upload every N-th placed sweep (the paper relocalizes every 10 s)
  double upload_voxel_m = 0.25;
  std::size_t upload_points = 8000;
  double tile_radius_m = 150.0;     ///< tiles fetched around the boat (with a tile cache)
  double status_period_s = 1.0;
  double lidar_timeout_s = 0.5;     ///< no sweep for this long: the LiDAR is silent
  double gnss_timeout_s = 1.0;      ///< no epoch for this long (five at 5 Hz): GNSS is silent
  double fault_memory_s = 60.0;     ///< clock jumps, dropped sweeps, packet loss are reported this long
};

struct RuntimeStats {
  std::size_t sweeps = 0, placed = 0, gnss_epochs = 0;
  std::size_t uploads_sent = 0, upload_bytes = 0, upload_failures = 0;
  std::size_t applied = 0, refused = 0, answered = 0;
  std::map<std::string, std::size_t> by_status;
  std::vector<double> correction_latency_ms, server_ms;  ///< one per answer (a few a minute)
  LatencyHistogram sweep_to_pose_ms;
  double matching_ms = 0.0;  ///< the odometry's preprocessing, matching and map over all sweeps
  std::size_t lidar_gaps = 0;  ///< times the LiDAR fell silent and came back
};

/// The FAULT_* bits of BoatStatus by name ("lidar_silent,gnss_silent"; "none").
std::string faultNames(std::uint32_t faults);

class OnboardRuntime {
 public:
  /// `link`, `tiles`, `logs` may be null (no shore, no cache, no files); outputs get every placed pose.
  OnboardRuntime(const pipeline::BoatSetup& setup, const geo::ProjectionSpec& projection, const RuntimeConfig& config,
                 link::ShoreLink* link, link::TileCache* tiles, RunLogs* logs, std::vector<PoseOutput*> outputs);

  /// One event of the sensor source; sweeps of LiDARs other than the odometry's are counted and ignored.
  void handle(SensorEvent& event);
  /// Corrections, tiles and the status (due once a second); call between events, with the source's health.
  void tick(const SensorHealth& health);
  /// Waits up to `timeout_s` for the answers to uploads still in flight.
  void drain(double timeout_s);

  const RuntimeStats& stats() const { return stats_; }
  BoatMode mode() const { return mode_; }
  std::uint32_t faults() const { return faults_; }
  const pipeline::OnlineLocalizer& localizer() const { return localizer_; }

 private:
  struct Upload {
    double sent_host_s = 0.0, scan_stamp_s = 0.0;
  };
  struct StatusPose {
    double stamp_s = 0.0;
    Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  };
  void logEvent(const SensorEvent& event);
  void onGnss(const GnssEpoch& epoch);
  void onSweep(LidarSweep& sweep);
  void afterPlaced(const pipeline::OnlineStep& step, const LidarSweep& sweep);
  void upload(const pipeline::OnlineStep& step);
  void applyCorrections();
  void fetchTiles(const Eigen::Vector3d& position_m);
  void updateFaults(const SensorHealth& health, double now_s);
  void publishStatus(const SensorHealth& health);
  void publishGnssOnlyPose(const GnssEpoch& epoch);
  BoatPoseSample poseSample(double stamp_s, const Eigen::Isometry3d& T_map_lidar, double latency_ms) const;
  double lastCorrectionAge_s() const;

  pipeline::BoatSetup setup_;
  geo::MapProjection projection_;
  RuntimeConfig config_;
  link::ShoreLink* link_;
  link::TileCache* tiles_;
  RunLogs* logs_;
  std::vector<PoseOutput*> outputs_;
  pipeline::OnlineLocalizer localizer_;
  RuntimeStats stats_;
  BoatMode mode_ = BoatMode::kInitializing;
  std::uint32_t faults_ = 0;
  std::map<std::uint32_t, Upload> uploads_;
  std::uint32_t request_id_ = 0, tile_request_id_ = 0;
  std::vector<Eigen::Vector3d> scan_;  ///< reused upload buffer
  std::optional<pipeline::OnlineStep> last_step_;
  std::optional<StatusPose> gnss_only_pose_;  ///< the last pose the GNSS alone gave (LiDAR silent)
  double last_sweep_host_s_ = -1.0, last_gnss_host_s_ = -1.0, last_status_host_s_ = -1e300;
  double last_applied_scan_s_ = -1.0, last_correction_latency_ms_ = -1.0, last_correction_shift_m_ = -1.0;
  std::uint32_t catalog_map_version_ = 0;  ///< of the last tile catalog received (BoatStatus.map_version)
  int last_gnss_quality_ = 0;
  double tile_size_m_ = 0.0, next_tile_request_host_s_ = 0.0;
  std::optional<map::TileId> last_tile_;
  std::size_t seen_drops_ = 0, seen_jumps_ = 0;
  double first_event_host_s_ = -1.0;  ///< the logs' received_s count from here
  double last_data_stamp_s_ = 0.0;    ///< UTC of the newest sweep or epoch
  double last_drop_host_s_ = -1e300;
};

}  // namespace rivermap::onboard
