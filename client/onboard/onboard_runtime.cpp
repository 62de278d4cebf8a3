#include "client/onboard/onboard_runtime.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "client/positioning/gnss_observation.hpp"
#include "shared/core/clocks.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/scan_codec.hpp"

namespace rivermap::onboard {

namespace {

const char* modeOfStep(const pipeline::OnlineStep& step) {
  return step.seeded_by_gnss ? "gnss" : step.float_guarded ? "float" : step.fix_refused ? "fix_refused" : "odometry";
}

}  // namespace

const char* toString(BoatMode mode) {
  switch (mode) {
    case BoatMode::kOutdoor: return "outdoor";
    case BoatMode::kIndoor: return "indoor";
    case BoatMode::kLost: return "lost";
    case BoatMode::kGnssOnly: return "gnss_only";
    case BoatMode::kInitializing: return "initializing";
  }
  return "?";
}

std::string faultNames(std::uint32_t faults) {
  static const std::pair<std::uint32_t, const char*> kNames[] = {
      {rivermap_msg_FAULT_LIDAR_SILENT, "lidar_silent"},     {rivermap_msg_FAULT_GNSS_SILENT, "gnss_silent"},
      {rivermap_msg_FAULT_CLOCK_JUMP, "clock_jump"},         {rivermap_msg_FAULT_SWEEPS_DROPPED, "sweeps_dropped"},
      {rivermap_msg_FAULT_PACKET_LOSS, "packet_loss"},       {rivermap_msg_FAULT_DIAGONAL_SILENT, "other_lidar_silent"}};
  std::string names;
  for (const auto& [bit, name] : kNames)
    if (faults & bit) names += (names.empty() ? "" : ",") + std::string(name);
  return names.empty() ? "none" : names;
}

OnboardRuntime::OnboardRuntime(const pipeline::BoatSetup& setup, const geo::ProjectionSpec& projection,
                               const RuntimeConfig& config, link::ShoreLink* link, link::TileCache* tiles, RunLogs* logs,
                               std::vector<PoseOutput*> outputs)
    : setup_(setup), projection_(projection), config_(config), link_(link), tiles_(tiles), logs_(logs),
      outputs_(std::move(outputs)), localizer_(setup, config.localizer) {}

void OnboardRuntime::handle(SensorEvent& event) {
  if (first_event_host_s_ < 0.0) first_event_host_s_ = steadySeconds();
  logEvent(event);
  if (auto* epoch = std::get_if<GnssEpoch>(&event)) return onGnss(*epoch);
  onSweep(std::get<LidarSweep>(event));
}

void OnboardRuntime::logEvent(const SensorEvent& event) {
  if (!logs_) return;
  const auto* epoch = std::get_if<GnssEpoch>(&event);
  const double host_s = epoch ? epoch->received_host_s : std::get<LidarSweep>(event).complete_host_s;
  logs_->event(host_s - first_event_host_s_, event);
}

void OnboardRuntime::onGnss(const GnssEpoch& epoch) {
  ++stats_.gnss_epochs;
  last_gnss_host_s_ = epoch.received_host_s;
  if (std::isfinite(epoch.fix.stamp_s)) last_data_stamp_s_ = std::max(last_data_stamp_s_, epoch.fix.stamp_s);
  last_gnss_quality_ = static_cast<int>(epoch.fix.kind);
  const auto observations = positioning::toObservations({epoch.fix}, projection_);
  if (observations.empty()) return;  // no satellite solution: nothing to observe
  localizer_.addGnss(observations.front());
  if (faults_ & rivermap_msg_FAULT_LIDAR_SILENT) publishGnssOnlyPose(epoch);
}

void OnboardRuntime::onSweep(LidarSweep& sweep) {
  if (sweep.lidar != config_.localizer.pass.lidar) return;  // the diagonal LiDAR: recorded, not matched (yet)
  ++stats_.sweeps;
  last_data_stamp_s_ = std::max(last_data_stamp_s_, sweep.stamp_s);
  // Back after a silence: the odometry's velocity is old, so its next guess is searched for around it.
  if (last_sweep_host_s_ >= 0.0 && sweep.complete_host_s - last_sweep_host_s_ > 2.0 * config_.lidar_timeout_s) {
    localizer_.lidarGap();
    ++stats_.lidar_gaps;
  }
  last_sweep_host_s_ = sweep.complete_host_s;
  faults_ &= ~static_cast<std::uint32_t>(rivermap_msg_FAULT_LIDAR_SILENT);
  if (const auto step = localizer_.step(sweep.cloud, sweep.stamp_s)) afterPlaced(*step, sweep);
}

void OnboardRuntime::afterPlaced(const pipeline::OnlineStep& step, const LidarSweep& sweep) {
  ++stats_.placed;
  stats_.matching_ms += step.estimate.preprocess_ms + step.estimate.register_ms + step.estimate.map_ms;
  if (logs_)
    logs_->sweep({step.stamp_s, modeOfStep(step), step.T_map_lidar, localizer_.corrector().T_map_odom(),
                  step.estimate.icp.inliers, step.estimate.icp.rmse_m});
  if (stats_.placed % config_.upload_every == 1 || config_.upload_every == 1) upload(step);
  const double latency_ms = 1e3 * (steadySeconds() - sweep.complete_host_s);
  stats_.sweep_to_pose_ms.add(latency_ms);
  const BoatPoseSample pose = poseSample(step.stamp_s, step.T_map_lidar, latency_ms);
  for (PoseOutput* output : outputs_) output->publish(pose);
  last_step_ = step;
}

void OnboardRuntime::upload(const pipeline::OnlineStep& step) {
  if (!link_) return;
  dds::downsampleForUpload(localizer_.lastDeskewed(), config_.upload_voxel_m, config_.upload_points, scan_);
  if (scan_.empty()) return;
  std::size_t bytes = 0;
  if (!link_->upload(++request_id_, step.stamp_s, step.T_map_lidar, localizer_.covarianceAt(step.stamp_s), scan_, &bytes)) {
    ++stats_.upload_failures;
    return;
  }
  uploads_[request_id_] = {steadySeconds(), step.stamp_s};
  ++stats_.uploads_sent;
  stats_.upload_bytes += bytes;
}

BoatPoseSample OnboardRuntime::poseSample(double stamp_s, const Eigen::Isometry3d& T_map_lidar, double latency_ms) const {
  BoatPoseSample pose;
  pose.stamp_s = stamp_s;
  pose.T_map_body = T_map_lidar * setup_.extrinsics.T_body_lidar.inverse();
  pose.covariance = localizer_.covarianceAt(stamp_s);
  pose.mode = mode_ == BoatMode::kInitializing ? (localizer_.outdoor() ? BoatMode::kOutdoor : BoatMode::kIndoor) : mode_;
  pose.gnss_quality = last_gnss_quality_;
  pose.last_correction_age_s = lastCorrectionAge_s();
  pose.latency_ms = latency_ms;
  if (last_step_ && stamp_s > last_step_->stamp_s) {
    const Eigen::Vector3d v = (T_map_lidar.translation() - last_step_->T_map_lidar.translation()) / (stamp_s - last_step_->stamp_s);
    pose.speed_mps = v.head<2>().norm();
    pose.course_rad = std::atan2(v.y(), v.x());
  }
  return pose;
}

double OnboardRuntime::lastCorrectionAge_s() const {
  if (last_applied_scan_s_ < 0.0 || !last_step_) return -1.0;
  return std::max(0.0, last_step_->stamp_s - last_applied_scan_s_);
}

}  // namespace rivermap::onboard
