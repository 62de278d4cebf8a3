#include "shared/tools/rivermap-fleet/topic_recorder.hpp"

#include <chrono>
#include <cstdio>

#include "rivermap/status.h"
#include "shared/core/clocks.hpp"
#include "shared/dds/message_conversions.hpp"

namespace rivermap::fleet {

TopicRecorder::TopicRecorder(const std::string& profile_xml, std::filesystem::path out,
                             const std::filesystem::path& security_folder)
    : out_(std::move(out)), participant_(0, profile_xml, security_folder) {
  status_reader_ = participant_.createReader(dds::Topic::kBoatStatus, dds::kEveryBoatPartition);
  pose_reader_ = participant_.createReader(dds::Topic::kBoatPose, dds::kEveryBoatPartition);
  thread_ = std::thread([this] { run(); });
}

TopicRecorder::~TopicRecorder() { stop(); }

void TopicRecorder::stop() {
  if (stop_.exchange(true)) return;
  thread_.join();
  takeStatuses();
  takePoses();
  for (auto* files : {&status_files_, &pose_files_})
    for (auto& [boat, file] : *files) std::fclose(file);
}

void TopicRecorder::run() {
  while (!stop_.load()) {
    takeStatuses();
    takePoses();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // poses come at 10 Hz, kept one deep
  }
}

std::FILE* TopicRecorder::fileFor(std::map<std::string, std::FILE*>& files, const std::string& boat, const char* suffix,
                                  const char* header) {
  auto it = files.find(boat);
  if (it != files.end()) return it->second;
  std::FILE* file = std::fopen((out_ / (boat + suffix)).c_str(), "w");
  if (!file) return nullptr;
  std::fputs(header, file);
  return files.emplace(boat, file).first->second;
}

void TopicRecorder::takeStatuses() {
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  for (int n; (n = dds_take(status_reader_, samples, infos, 16, 16)) > 0;) {
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& s = *static_cast<const rivermap_msg_BoatStatus*>(samples[i]);
      std::FILE* f = fileFor(status_files_, s.boat_id, ".topic_status.csv",
                             "received_host_s,stamp_s,mode,sensor_faults,gnss_quality,sweeps_processed,sweeps_dropped,"
                             "clock_jumps,lidar_age_s,gnss_age_s,packet_loss_ratio,corrections_applied,last_correction_age_s\n");
      if (!f) continue;
      std::fprintf(f, "%.3f,%.3f,%d,%u,%u,%u,%u,%u,%.3f,%.3f,%.4f,%u,%.2f\n", steadySeconds(), dds::toSeconds(s.stamp),
                   static_cast<int>(s.mode), s.sensor_faults, s.gnss_quality, s.sweeps_processed, s.sweeps_dropped, s.clock_jumps,
                   s.lidar_age_s, s.gnss_age_s, s.packet_loss_ratio, s.corrections_applied, s.last_correction_age_s);
    }
    dds_return_loan(status_reader_, samples, n);
  }
}

void TopicRecorder::takePoses() {
  void* samples[32] = {nullptr};
  dds_sample_info_t infos[32];
  for (int n; (n = dds_take(pose_reader_, samples, infos, 32, 32)) > 0;) {
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& p = *static_cast<const rivermap_msg_BoatPose*>(samples[i]);
      std::FILE* f = fileFor(pose_files_, p.boat_id, ".topic_pose.csv",
                             "stamp_s,x_m,y_m,z_m,mode,gnss_quality,last_correction_age_s,latency_ms\n");
      if (!f) continue;
      const Eigen::Vector3d t = dds::toIsometry(p.pose.pose).translation();
      std::fprintf(f, "%.3f,%.3f,%.3f,%.3f,%d,%u,%.2f,%.2f\n", dds::toSeconds(p.stamp), t.x(), t.y(), t.z(),
                   static_cast<int>(p.mode), p.gnss_quality, p.last_correction_age_s, p.latency_ms);
    }
    dds_return_loan(pose_reader_, samples, n);
  }
}

}  // namespace rivermap::fleet
