#pragma once
// The console's DDS participant. It only reads: the boats' statuses and poses, the server's status, fleet
// view, corrections and tile catalog. It creates no writer, so nothing the console does can move a boat.
#include <dds/dds.h>

#include <filesystem>
#include <string>

#include "shared/dds/participant.hpp"

namespace rivermap::console {

class FleetView;

class ConsoleReader {
 public:
  /// `security_folder`: the console's DDS Security identity (rivermap-pki enrol console); empty: plain.
  /// Throws InputError for a bad identity, std::runtime_error with Cyclone's reason when the participant
  /// cannot be made.
  ConsoleReader(dds_domainid_t domain, const std::string& profile_xml,
                const std::filesystem::path& security_folder = {});
  ~ConsoleReader();
  ConsoleReader(const ConsoleReader&) = delete;
  ConsoleReader& operator=(const ConsoleReader&) = delete;

  /// Blocks until a sample arrives on any topic or `timeout` passes.
  void wait(dds_duration_t timeout);
  /// Takes every sample that arrived into the view; returns how many.
  std::size_t takeInto(FleetView& view, double host_s);
  dds_entity_t participant() const { return participant_.handle(); }

 private:
  dds::Participant participant_;
  dds_entity_t waitset_ = 0;
  dds_entity_t status_ = 0, pose_ = 0, fleet_ = 0, server_ = 0, correction_ = 0, catalog_ = 0, map_changes_ = 0;
};

}  // namespace rivermap::console
