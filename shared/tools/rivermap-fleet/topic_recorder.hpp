#pragma once
// What shore operations see of each boat: rivermap-fleet subscribes to rivermap/boat_status and
// rivermap/boat_pose like any console would, and writes every sample it receives, per boat, to
// <out>/<boat>.topic_status.csv and <boat>.topic_pose.csv (the tests read the statuses a fault produced
// from there, as they went over DDS).
#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include "shared/dds/participant.hpp"

namespace rivermap::fleet {

class TopicRecorder {
 public:
  /// `security_folder`: a console identity when the fleet runs secure; empty: plain.
  /// Throws std::runtime_error when the participant or a reader cannot be created.
  TopicRecorder(const std::string& profile_xml, std::filesystem::path out,
                const std::filesystem::path& security_folder = {});
  ~TopicRecorder();
  TopicRecorder(const TopicRecorder&) = delete;
  TopicRecorder& operator=(const TopicRecorder&) = delete;

  /// Stops reading and closes the files.
  void stop();

 private:
  void run();
  void takeStatuses();
  void takePoses();
  std::FILE* fileFor(std::map<std::string, std::FILE*>& files, const std::string& boat, const char* suffix, const char* header);

  std::filesystem::path out_;
  dds::Participant participant_;
  dds_entity_t status_reader_ = 0, pose_reader_ = 0;
  std::map<std::string, std::FILE*> status_files_, pose_files_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace rivermap::fleet
