// OnboardRuntime, its shore and status side: corrections by scan time, tiles around the boat, the sensor
// faults and the status topic, the GNSS-only pose while the LiDAR is silent.
#include <algorithm>
#include <thread>

#include "client/onboard/onboard_runtime.hpp"
#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/heading_from_baseline.hpp"
#include "shared/core/clocks.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::onboard {

namespace {

constexpr double kTileRequestPeriod_s = 10.0;  ///< asked again now and then, in case an answer was lost
constexpr double kPacketLossFault = 0.05;

}  // namespace

void OnboardRuntime::tick(const SensorHealth& health) {
  const double now_s = steadySeconds();
  applyCorrections();
  if (last_step_) fetchTiles(last_step_->T_map_lidar.translation());
  updateFaults(health, now_s);
  if (now_s - last_status_host_s_ >= config_.status_period_s) {
    publishStatus(health);
    // On a fixed grid: a status every period on average, whatever the phase of the ticks (from the tick's
    // time, the period grew by up to a tick, 1.025 s); after a stall the grid starts anew.
    const bool on_time = now_s - last_status_host_s_ < 2.0 * config_.status_period_s;
    last_status_host_s_ = on_time ? last_status_host_s_ + config_.status_period_s : now_s;
  }
}

void OnboardRuntime::applyCorrections() {
  if (!link_) return;
  for (const auto& c : link_->takeCorrections()) {
    CorrectionRow row;
    row.request_id = c.request_id;
    row.scan_stamp_s = c.scan_stamp_s;
    if (const auto found = uploads_.find(c.request_id); found != uploads_.end()) {
      row.latency_ms = 1e3 * (steadySeconds() - found->second.sent_host_s);
      stats_.correction_latency_ms.push_back(row.latency_ms);
      last_correction_latency_ms_ = row.latency_ms;
      uploads_.erase(found);
    }
    if (c.status != rivermap_msg_CORRECTION_REJECTED && c.status != rivermap_msg_CORRECTION_BUSY)
      stats_.server_ms.push_back(c.processing_ms);
    row.server_ms = c.processing_ms;
    row.status = dds::toString(c.status);
    ++stats_.by_status[row.status];
    ++stats_.answered;
    row.verdict = "not applied";
    // Degenerate answers still pin the directions the scan sees; their covariance leaves the others to the
    // boat (the Kalman update of MapCorrector weighs each axis).
    if ((c.status == rivermap_msg_CORRECTION_OK || c.status == rivermap_msg_CORRECTION_DEGENERATE) && last_step_) {
      const Eigen::Isometry3d before = localizer_.corrector().T_map_odom();
      const auto verdict = localizer_.corrector().apply(c.scan_stamp_s, c.T_map_sensor, c.covariance, &row.mahalanobis2);
      row.verdict = positioning::toString(verdict);
      const Eigen::Isometry3d moved = localizer_.corrector().T_map_odom() * before.inverse() * last_step_->T_map_lidar;
      row.shift_m = (moved.translation() - last_step_->T_map_lidar.translation()).norm();
      last_correction_shift_m_ = row.shift_m;
      const bool applied = verdict == positioning::CorrectionVerdict::kApplied;
      (applied ? stats_.applied : stats_.refused)++;
      if (applied) last_applied_scan_s_ = std::max(last_applied_scan_s_, c.scan_stamp_s);
    }
    row.fitness_m = c.fitness_m;
    row.inlier_ratio = c.inlier_ratio;
    row.reason = c.reason;
    row.T_map_sensor = c.T_map_sensor;
    row.received_s = steadySeconds() - std::max(0.0, first_event_host_s_);
    if (logs_) logs_->correction(row);
  }
}

void OnboardRuntime::fetchTiles(const Eigen::Vector3d& position_m) {
  if (!tiles_ || !link_) return;
  if (auto catalog = link_->takeCatalog()) {
    tile_size_m_ = catalog->tile_size_m;
    // A new map version (the fleet's changes applied on shore): ask now for the tiles that changed.
    if (catalog_map_version_ != 0 && catalog->map_version != catalog_map_version_) next_tile_request_host_s_ = 0.0;
    catalog_map_version_ = catalog->map_version;
  }
  link_->takeChunks([&](const rivermap_msg_TileChunk& chunk) { tiles_->accept(chunk); });
  if (tile_size_m_ <= 0.0) return;
  const double now_s = steadySeconds();
  const auto here = map::tileOf(position_m.x(), position_m.y(), tile_size_m_);
  // Ask when entering a new tile, and again now and then in case an answer was lost.
  if (last_tile_ && here == *last_tile_ && now_s < next_tile_request_host_s_) return;
  link_->requestTiles(++tile_request_id_, position_m.head<2>(), config_.tile_radius_m, tiles_->held());
  last_tile_ = here;
  next_tile_request_host_s_ = now_s + kTileRequestPeriod_s;
}

void OnboardRuntime::updateFaults(const SensorHealth& health, double now_s) {
  std::uint32_t faults = 0;
  const bool lidar_silent = last_sweep_host_s_ < 0.0 ? stats_.gnss_epochs > 0 : now_s - last_sweep_host_s_ > config_.lidar_timeout_s;
  const bool gnss_silent = last_gnss_host_s_ < 0.0 ? stats_.sweeps > 0 : now_s - last_gnss_host_s_ > config_.gnss_timeout_s;
  if (lidar_silent) faults |= rivermap_msg_FAULT_LIDAR_SILENT;
  if (gnss_silent) faults |= rivermap_msg_FAULT_GNSS_SILENT;
  std::size_t drops = 0, jumps = 0;
  double last_jump_s = -1e300;
  for (const auto& lidar : health.lidars) {
    drops += lidar.sweeps_dropped;
    jumps += lidar.clock_jumps;
    last_jump_s = std::max(last_jump_s, lidar.last_clock_jump_host_s);
    if (lidar.recent_loss_ratio > kPacketLossFault) faults |= rivermap_msg_FAULT_PACKET_LOSS;
    if (lidar.lidar != config_.localizer.pass.lidar && lidar.last_sweep_host_s >= 0.0 &&
        now_s - lidar.last_sweep_host_s > config_.lidar_timeout_s)
      faults |= rivermap_msg_FAULT_DIAGONAL_SILENT;
  }
  if (drops > seen_drops_) last_drop_host_s_ = now_s, seen_drops_ = drops;
  if (now_s - last_drop_host_s_ < config_.fault_memory_s) faults |= rivermap_msg_FAULT_SWEEPS_DROPPED;
  if (jumps > 0 && now_s - last_jump_s < config_.fault_memory_s) faults |= rivermap_msg_FAULT_CLOCK_JUMP;
  seen_jumps_ = jumps;
  faults_ = faults;
  if (lidar_silent && gnss_silent) mode_ = BoatMode::kLost;
  else if (lidar_silent) mode_ = BoatMode::kGnssOnly;
  else if (!localizer_.started()) mode_ = BoatMode::kInitializing;
  else mode_ = localizer_.outdoor() ? BoatMode::kOutdoor : BoatMode::kIndoor;
}

void OnboardRuntime::publishStatus(const SensorHealth& health) {
  const double now_s = steadySeconds();
  double loss = 0.0;
  for (const auto& lidar : health.lidars)
    if (lidar.lidar == config_.localizer.pass.lidar) loss = lidar.recent_loss_ratio;
  if (logs_ && first_event_host_s_ >= 0.0)  // the log's clock starts at the first event (BoatStatus goes out before)
    logs_->status({now_s - first_event_host_s_, last_data_stamp_s_, toString(mode_), faults_, stats_.sweeps,
                   stats_.placed, seen_drops_, seen_jumps_, last_sweep_host_s_ < 0.0 ? -1.0 : now_s - last_sweep_host_s_,
                   last_gnss_host_s_ < 0.0 ? -1.0 : now_s - last_gnss_host_s_, loss});
  if (!link_) return;
  rivermap_msg_BoatStatus status{};
  // The newest pose there is: the last placed sweep's, or the GNSS's alone while the LiDAR is silent.
  if (gnss_only_pose_ && (!last_step_ || gnss_only_pose_->stamp_s > last_step_->stamp_s)) {
    status.stamp = dds::toStamp(gnss_only_pose_->stamp_s);
    dds::toMessage(gnss_only_pose_->T_map_lidar, gnss_only_pose_->covariance, status.pose);
  } else {
    const double stamp_s = last_step_ ? last_step_->stamp_s : utcSeconds();
    status.stamp = dds::toStamp(stamp_s);
    if (last_step_) dds::toMessage(last_step_->T_map_lidar, localizer_.covarianceAt(stamp_s), status.pose);
  }
  status.mode = static_cast<rivermap_msg_PositioningMode>(mode_);
  status.gnss_quality = static_cast<std::uint8_t>(last_gnss_quality_);
  status.uploads_sent = static_cast<std::uint32_t>(stats_.uploads_sent);
  status.corrections_applied = static_cast<std::uint32_t>(stats_.applied);
  status.corrections_refused = static_cast<std::uint32_t>(stats_.refused);
  status.last_correction_age_s = lastCorrectionAge_s();
  status.last_correction_latency_ms = last_correction_latency_ms_;
  status.last_correction_shift_m = last_correction_shift_m_;
  status.map_version = catalog_map_version_;
  status.tiles_held = tiles_ ? static_cast<std::uint32_t>(tiles_->held().size()) : 0u;
  status.sensor_faults = faults_;
  status.sweeps_processed = static_cast<std::uint32_t>(stats_.sweeps);
  status.sweeps_dropped = static_cast<std::uint32_t>(seen_drops_);
  status.clock_jumps = static_cast<std::uint32_t>(seen_jumps_);
  status.lidar_age_s = last_sweep_host_s_ < 0.0 ? -1.0 : now_s - last_sweep_host_s_;
  status.gnss_age_s = last_gnss_host_s_ < 0.0 ? -1.0 : now_s - last_gnss_host_s_;
  for (const auto& lidar : health.lidars)
    if (lidar.lidar == config_.localizer.pass.lidar) {
      status.lidar_clock_offset_s = lidar.clock_offset_s;
      status.packet_loss_ratio = lidar.recent_loss_ratio;
    }
  link_->publishStatus(status);
}

// While the LiDAR is silent the GNSS alone places the boat: the antenna through the lever arm, turned as the
// boat last was (the odometry's heading, or the course over ground before any sweep was placed).
void OnboardRuntime::publishGnssOnlyPose(const GnssEpoch& epoch) {
  const auto* last = localizer_.lastGnss();
  if (!last || last->stamp_s != epoch.fix.stamp_s) return;
  Eigen::Matrix3d R_map_lidar = Eigen::Matrix3d::Identity();
  double heading_sigma_rad = M_PI;
  if (last_step_) R_map_lidar = last_step_->T_map_lidar.linear(), heading_sigma_rad = 0.05;
  else if (std::isfinite(last->course_rad))
    R_map_lidar = Eigen::AngleAxisd(last->course_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                  setup_.extrinsics.T_body_lidar.linear(), heading_sigma_rad = 0.1;
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();
  T_map_lidar.linear() = R_map_lidar;
  T_map_lidar.translation() = last->p_map_antenna - R_map_lidar * setup_.extrinsics.antennaInLidar_m();
  BoatPoseSample pose = poseSample(last->stamp_s, T_map_lidar, 1e3 * (steadySeconds() - epoch.received_host_s));
  pose.mode = BoatMode::kGnssOnly;
  pose.covariance.setZero();
  pose.covariance.diagonal() << std::pow(last->sigma_horizontal_m, 2), std::pow(last->sigma_horizontal_m, 2),
      std::pow(last->sigma_vertical_m, 2), 0.035 * 0.035, 0.035 * 0.035, heading_sigma_rad * heading_sigma_rad;
  if (std::isfinite(last->speed_mps)) pose.speed_mps = last->speed_mps;
  if (std::isfinite(last->course_rad)) pose.course_rad = last->course_rad;
  for (PoseOutput* output : outputs_) output->publish(pose);
  gnss_only_pose_ = StatusPose{pose.stamp_s, T_map_lidar, pose.covariance};
}

void OnboardRuntime::drain(double timeout_s) {
  const double until_s = steadySeconds() + (uploads_.empty() ? 0.0 : timeout_s);
  while (!uploads_.empty() && steadySeconds() < until_s) {
    applyCorrections();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace rivermap::onboard
