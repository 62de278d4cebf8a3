#pragma once
// What the onboard runtime writes while it runs: the boat's TUM trajectory, a CSV row per placed sweep, per
// correction, per status second and per sensor event handled (the order a replay can reproduce). Streamed, not kept in memory (a boat runs for hours), each under a temporary name and
// renamed into place by close(), so a file under its final name is always whole.
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>

#include "client/onboard/sensor_events.hpp"

namespace rivermap::onboard {

/// One text file written as it goes and renamed into place at close() (or by the destructor).
class StreamedFile {
 public:
  StreamedFile(std::filesystem::path path, const std::string& header);
  ~StreamedFile();
  StreamedFile(const StreamedFile&) = delete;
  StreamedFile& operator=(const StreamedFile&) = delete;
  void write(const char* line) { stream_ << line; }
  /// Flushes, closes, renames; throws std::runtime_error naming the file on failure. Idempotent.
  void close();

 private:
  std::filesystem::path path_, temporary_;
  std::ofstream stream_;
  bool closed_ = false;
};

struct SweepRow {
  double stamp_s = 0.0;
  const char* mode = "";  ///< gnss, float, fix_refused, odometry
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity(), T_map_odom = Eigen::Isometry3d::Identity();
  std::size_t inliers = 0;
  double rmse_m = 0.0;
};

struct CorrectionRow {
  std::uint32_t request_id = 0;
  double scan_stamp_s = 0.0, latency_ms = -1.0, server_ms = 0.0;
  std::string status, verdict, reason;
  double mahalanobis2 = 0.0, fitness_m = 0.0, inlier_ratio = 0.0, shift_m = 0.0;
  double received_s = 0.0;  ///< since the runtime's first event (host clock)
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
};

struct StatusRow {
  double host_s = 0.0;      ///< since the runtime's first event
  double data_stamp_s = 0.0;  ///< UTC of the newest sweep or epoch placed or received
  const char* mode = "";
  std::uint32_t faults = 0;  ///< FAULT_* bits (idl/rivermap/status.idl)
  std::size_t sweeps = 0, placed = 0, dropped = 0, clock_jumps = 0;
  double lidar_age_s = -1.0, gnss_age_s = -1.0, packet_loss_ratio = 0.0;
};

class RunLogs {
 public:
  /// `trajectory`: the TUM file; the sweep, correction and status logs go beside it (<trajectory>.sweeps.csv,
  /// `corrections`, default <trajectory>.corrections.csv, <trajectory>.status.csv, <trajectory>.events.csv).
  RunLogs(const std::filesystem::path& trajectory, const std::filesystem::path& corrections = {});
  void sweep(const SweepRow& row);
  void correction(const CorrectionRow& row);
  void status(const StatusRow& row);
  /// `host_s`: since the runtime's first event. Epochs without a time are left out (they place nothing).
  void event(double host_s, const SensorEvent& event);
  void close();

 private:
  StreamedFile trajectory_, sweeps_, corrections_, status_, events_;
  std::string event_line_;  ///< reused
};

}  // namespace rivermap::onboard
