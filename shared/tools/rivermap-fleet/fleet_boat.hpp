#pragma once
// One boat of rivermap-fleet and the processes that make it sail. Recorded: rivermap-client replays its pass
// folder. Live: the boat's configuration is written from the pass (rivermap-client --write-config), the live
// client starts on it and tells the fleet it is sailing (sd_notify READY=1), then rivermap-replay plays the
// pass's captures as UDP packets and its NMEA log into a pseudo-terminal, which a real gpsd reads and serves
// to the client: the path a boat runs, sensor by sensor.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "shared/core/child_process.hpp"
#include "shared/tools/rivermap-fleet/notify_listener.hpp"

namespace rivermap::fleet {

namespace fs = std::filesystem;

struct BoatSpec {
  std::string name;
  fs::path pass;
  std::size_t first = 0;  ///< the sweep the boat powers on at
};

/// NAME=PASS_FOLDER or NAME=PASS_FOLDER@FIRST_SWEEP; throws InputError naming the argument.
BoatSpec parseBoat(const std::string& text);

struct FleetSettings {
  fs::path bin, out, dds_profile;
  std::vector<std::pair<std::string, std::string>> env;  ///< the fleet's DDS tag for every child
  bool server = true;
  double rate = 0.0;  ///< recorded boats' replay speed (live boats sail at sensor rate)
  std::size_t every = 100, frames = 0;
  // Live boats
  double lidar_late_s = 3.0;  ///< the LiDARs start this long after the GNSS stream (a boat powering on)
  int port_offset = 100;      ///< boat i: LiDAR ports + port_offset + 20 i, gpsd on 22947 + port_offset + 20 i
  std::vector<std::string> replay_args;  ///< extra rivermap-replay options (faults) for every live boat
  fs::path pki;  ///< DDS Security: each participant's identity is pki/identities/<name>; empty: plain
  /// "--security <pki>/identities/<name>", or nothing when the fleet runs plain.
  std::vector<std::string> securityArgs(const std::string& name) const;
};

class FleetBoat {
 public:
  FleetBoat(BoatSpec spec, const FleetSettings& settings, std::size_t index);
  const BoatSpec& spec() const { return spec_; }
  fs::path trajectory() const { return settings_.out / (spec_.name + ".tum"); }
  fs::path log() const { return settings_.out / (spec_.name + ".log"); }

  void startRecorded();
  /// Writes the configuration and starts the live client; the streams start with startStreams().
  void startLiveClient();
  bool clientReady();
  void startStreams();
  /// Live: once the replay has ended, stops gpsd and the client `grace_s` later. True while the client runs.
  bool poll(double now_s, double grace_s);
  /// The client's exit code (waits up to 5 s), or -1.
  int finish();

 private:
  int portOffset() const { return settings_.port_offset + 20 * static_cast<int>(index_); }
  int gpsdPort() const { return 22947 + portOffset(); }
  double replayFrom_s() const;
  void stopStreams();

  BoatSpec spec_;
  const FleetSettings& settings_;
  std::size_t index_;
  std::unique_ptr<NotifyListener> notify_;
  std::unique_ptr<ChildProcess> client_, replay_, gpsd_;
  double replay_ended_s_ = -1.0;
};

}  // namespace rivermap::fleet
