#include "client/onboard/run_logs.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "client/onboard/event_log.hpp"
#include "client/positioning/pose_track.hpp"

namespace rivermap::onboard {

StreamedFile::StreamedFile(std::filesystem::path path, const std::string& header)
    : path_(std::move(path)), temporary_(path_.string() + ".tmp-" + std::to_string(::getpid())) {
  stream_.open(temporary_);
  if (!stream_) throw std::runtime_error(path_.string() + ": cannot create");
  stream_ << header;
}

StreamedFile::~StreamedFile() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; the temporary stays for inspection
  }
}

void StreamedFile::close() {
  if (closed_) return;
  closed_ = true;
  stream_.flush();
  const bool ok = static_cast<bool>(stream_);
  stream_.close();
  if (!ok) throw std::runtime_error(path_.string() + ": write failed");
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error) throw std::runtime_error(path_.string() + ": cannot rename into place (" + error.message() + ")");
}

RunLogs::RunLogs(const std::filesystem::path& trajectory, const std::filesystem::path& corrections)
    : trajectory_(trajectory, "# t x y z qx qy qz qw  (UTC s, map frame m)\n"),
      sweeps_(trajectory.string() + ".sweeps.csv",
              "stamp_s,mode,x_m,y_m,z_m,yaw_deg,map_from_odom_x_m,map_from_odom_y_m,map_from_odom_yaw_deg,inliers,rmse_m\n"),
      corrections_(corrections.empty() ? std::filesystem::path(trajectory.string() + ".corrections.csv") : corrections,
                   "request_id,scan_stamp_s,latency_ms,server_ms,status,verdict,mahalanobis2,fitness_m,inlier_ratio,"
                   "correction_m,received_s,x_m,y_m,z_m,yaw_deg,reason\n"),
      status_(trajectory.string() + ".status.csv",
              "host_s,data_stamp_s,mode,faults,sweeps,placed,dropped,clock_jumps,lidar_age_s,gnss_age_s,packet_loss\n"),
      events_(trajectory.string() + ".events.csv", eventLogHeader()) {}

void RunLogs::sweep(const SweepRow& r) {
  char line[320];
  const Eigen::Vector3d t = r.T_map_lidar.translation();
  const Eigen::Quaterniond q(r.T_map_lidar.linear());
  std::snprintf(line, sizeof(line), "%.6f %.4f %.4f %.4f %.9f %.9f %.9f %.9f\n", r.stamp_s, t.x(), t.y(), t.z(), q.x(), q.y(),
                q.z(), q.w());
  trajectory_.write(line);
  constexpr double kDeg = 180.0 / M_PI;
  std::snprintf(line, sizeof(line), "%.6f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu,%.4f\n", r.stamp_s, r.mode, t.x(), t.y(),
                t.z(), positioning::yawOf(r.T_map_lidar.linear()) * kDeg, r.T_map_odom.translation().x(),
                r.T_map_odom.translation().y(), positioning::yawOf(r.T_map_odom.linear()) * kDeg, r.inliers, r.rmse_m);
  sweeps_.write(line);
}

void RunLogs::correction(const CorrectionRow& r) {
  char line[768];
  const Eigen::Vector3d& t = r.T_map_sensor.translation();
  std::snprintf(line, sizeof(line), "%u,%.6f,%.2f,%.2f,%s,%s,%.3f,%.4f,%.3f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,\"%s\"\n",
                r.request_id, r.scan_stamp_s, r.latency_ms, r.server_ms, r.status.c_str(), r.verdict.c_str(), r.mahalanobis2,
                r.fitness_m, r.inlier_ratio, r.shift_m, r.received_s, t.x(), t.y(), t.z(),
                positioning::yawOf(r.T_map_sensor.linear()) * 180.0 / M_PI, r.reason.c_str());
  corrections_.write(line);
}

void RunLogs::status(const StatusRow& r) {
  char line[256];
  std::snprintf(line, sizeof(line), "%.3f,%.3f,%s,%u,%zu,%zu,%zu,%zu,%.3f,%.3f,%.4f\n", r.host_s, r.data_stamp_s, r.mode,
                r.faults, r.sweeps, r.placed, r.dropped, r.clock_jumps, r.lidar_age_s, r.gnss_age_s, r.packet_loss_ratio);
  status_.write(line);
}

void RunLogs::event(double host_s, const SensorEvent& event) {
  if (const auto* epoch = std::get_if<GnssEpoch>(&event)) {
    if (!std::isfinite(epoch->fix.stamp_s)) return;
    formatEventRow(host_s, nullptr, 0.0, &epoch->fix, event_line_);
  } else {
    const auto& sweep = std::get<LidarSweep>(event);
    formatEventRow(host_s, &sweep.lidar, sweep.stamp_s, nullptr, event_line_);
  }
  events_.write(event_line_.c_str());
}

void RunLogs::close() {
  trajectory_.close();
  sweeps_.close();
  corrections_.close();
  status_.close();
  events_.close();
}

}  // namespace rivermap::onboard
