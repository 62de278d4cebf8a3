#include "shared/tools/rivermap-fleet/fleet_boat.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::fleet {

BoatSpec parseBoat(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--boat " + text + ": expected NAME=PASS_FOLDER[@FIRST_SWEEP]");
  BoatSpec boat;
  boat.name = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  const auto at = rest.rfind('@');
  if (at != std::string::npos) {
    try {
      boat.first = std::stoul(rest.substr(at + 1));
    } catch (const std::exception&) {
      throw InputError("--boat " + text + ": FIRST_SWEEP after '@' is not a number");
    }
    rest = rest.substr(0, at);
  }
  boat.pass = rest;
  return boat;
}

std::vector<std::string> FleetSettings::securityArgs(const std::string& name) const {
  if (pki.empty()) return {};
  return {"--security", (pki / "identities" / name).string()};
}

FleetBoat::FleetBoat(BoatSpec spec, const FleetSettings& settings, std::size_t index)
    : spec_(std::move(spec)), settings_(settings), index_(index) {
  dataset::PassDataset::open(spec_.pass);  // fail now, naming the folder, not in a child
  fs::remove(log());
}

void FleetBoat::startRecorded() {
  std::vector<std::string> args{(settings_.bin / "rivermap-client").string(), spec_.pass.string(), "--boat-id", spec_.name,
                                "--dds-profile", settings_.dds_profile.string(), "--rate", std::to_string(settings_.rate),
                                "--every", std::to_string(settings_.every), "--first", std::to_string(spec_.first),
                                "-o", trajectory().string(), "-q", "--tiles", (settings_.out / (spec_.name + "_tiles")).string()};
  if (settings_.server) args.insert(args.end(), {"--wait-server", "30"});
  if (settings_.frames) args.insert(args.end(), {"--frames", std::to_string(settings_.frames)});
  const auto security = settings_.securityArgs(spec_.name);
  args.insert(args.end(), security.begin(), security.end());
  client_ = std::make_unique<ChildProcess>(args, settings_.env, log().string());
}

void FleetBoat::startLiveClient() {
  const fs::path config = settings_.out / (spec_.name + ".yaml");
  const std::string client = (settings_.bin / "rivermap-client").string();
  ChildProcess writer({client, spec_.pass.string(), "--write-config", config.string(), "--boat-id", spec_.name,
                       "--port-offset", std::to_string(portOffset()), "--gpsd-port", std::to_string(gpsdPort()),
                       "--every", std::to_string(settings_.every), "--dds-profile", settings_.dds_profile.string(),
                       "--tiles", (settings_.out / (spec_.name + "_tiles")).string()},
                      settings_.env, log().string());
  if (writer.wait(std::chrono::seconds(30)) != 0) throw InputError(spec_.pass.string() + ": no boat configuration could be written (see " + log().string() + ")");
  notify_ = std::make_unique<NotifyListener>("rivermap-fleet-" + std::to_string(::getpid()) + "-" + spec_.name);
  std::vector<std::string> args{client, "--config", config.string(), "-o", trajectory().string(), "-q"};
  const auto security = settings_.securityArgs(spec_.name);
  args.insert(args.end(), security.begin(), security.end());
  if (settings_.server) args.insert(args.end(), {"--wait-server", "30"});
  auto env = settings_.env;
  env.emplace_back("NOTIFY_SOCKET", notify_->address());
  client_ = std::make_unique<ChildProcess>(args, env, log().string());
}

bool FleetBoat::clientReady() { return notify_ && notify_->ready(); }

double FleetBoat::replayFrom_s() const {
  const auto pass = dataset::PassDataset::open(spec_.pass);
  const auto& frames = pass.frames(pass.manifest().lidars.front().name);
  if (frames.empty() || spec_.first == 0) return 0.0;
  const double first_s = frames[std::min(spec_.first, frames.size() - 1)].stamp_s - frames.front().stamp_s;
  return std::max(0.0, first_s - settings_.lidar_late_s);
}

void FleetBoat::startStreams() {
  const fs::path pty = settings_.out / (spec_.name + ".gnss.pty");
  std::vector<std::string> args{(settings_.bin / "rivermap-replay").string(), spec_.pass.string(), "--port-offset",
                                std::to_string(portOffset()), "--nmea-pty", pty.string(), "--start-after", "2",
                                "--from", std::to_string(replayFrom_s()), "-q"};
  const auto pass = dataset::PassDataset::open(spec_.pass);
  if (settings_.lidar_late_s > 0.0)
    for (const auto& lidar : pass.manifest().lidars)
      args.insert(args.end(), {"--lidar-silence", lidar.name + ":0:" + std::to_string(settings_.lidar_late_s)});
  if (settings_.frames)
    args.insert(args.end(), {"--duration", std::to_string(settings_.lidar_late_s + 0.1 * static_cast<double>(settings_.frames) + 0.05)});
  args.insert(args.end(), settings_.replay_args.begin(), settings_.replay_args.end());
  const fs::path replay_log = settings_.out / (spec_.name + ".replay.log");
  fs::remove(replay_log);
  replay_ = std::make_unique<ChildProcess>(args, settings_.env, replay_log.string());
  for (int i = 0; i < 100 && !fs::exists(pty) && replay_->running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!fs::exists(pty)) throw InputError(spec_.pass.string() + ": the replay made no pseudo-terminal (see " + replay_log.string() + ")");
  // -N foreground, -n poll the device at once, -b read-only (gpsd's probes would go back into the pty).
  const fs::path gpsd_log = settings_.out / (spec_.name + ".gpsd.log");
  fs::remove(gpsd_log);
  gpsd_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{"/usr/sbin/gpsd", "-N", "-n", "-b", "-S", std::to_string(gpsdPort()), fs::canonical(pty).string()},
      std::vector<std::pair<std::string, std::string>>{}, gpsd_log.string());
}

void FleetBoat::stopStreams() {
  for (auto* process : {replay_.get(), gpsd_.get()})
    if (process) {
      process->signal(SIGTERM);
      if (process->wait(std::chrono::seconds(3)) < 0) process->signal(SIGKILL);
    }
}

bool FleetBoat::poll(double now_s, double grace_s) {
  if (notify_) notify_->ready();  // keep reading: a full socket would block the client's sd_notify
  const bool running = client_ && client_->running();
  if (!replay_) return running;
  if (!running) {
    stopStreams();
    return false;
  }
  if (replay_ended_s_ < 0.0 && !replay_->running()) replay_ended_s_ = now_s;
  if (replay_ended_s_ >= 0.0 && now_s - replay_ended_s_ >= grace_s) {
    stopStreams();
    client_->signal(SIGTERM);
  }
  return true;
}

int FleetBoat::finish() {
  const int rc = client_ ? client_->wait(std::chrono::seconds(5)) : -1;
  stopStreams();
  return rc;
}

}  // namespace rivermap::fleet
