#include "client/replay/replay_session.hpp"

#include <cmath>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "client/replay/looped_stream.hpp"
#include "client/replay/nmea_stream.hpp"
#include "client/replay/udp_sink.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace {

void checkNames(const std::vector<LidarSource>& lidars) {
  for (std::size_t i = 0; i < lidars.size(); ++i) {
    if (lidars[i].name == kGnssStreamName)
      throw InputError("LiDAR '" + kGnssStreamName + "' (" + lidars[i].capture.file.string() + "): '" +
                       kGnssStreamName + "' names the GNSS log in faults and reports; give the LiDAR another name");
    for (std::size_t j = 0; j < i; ++j)
      if (lidars[j].name == lidars[i].name)
        throw InputError("LiDAR '" + lidars[i].name + "' (" + lidars[i].capture.file.string() +
                         "): a LiDAR of that name is played already (" + lidars[j].capture.file.string() + ")");
  }
}

std::string portsText(const velodyne::VelodynePorts& ports) {
  return std::to_string(ports.data) + "/" + std::to_string(ports.position);
}

}  // namespace

ReplaySession::ReplaySession(const ReplayConfig& config) {
  validatePlaySettings(config.play);
  std::vector<LidarSource> lidars;
  std::filesystem::path log = config.nmea_log;
  if (!config.pass.empty()) {
    PassSources pass = passSources(config.pass, config.skip_lidars);
    lidars = std::move(pass.lidars);
    if (log.empty()) log = pass.nmea_log;
  } else if (!config.skip_lidars.empty()) {
    throw InputError("--skip-lidar " + config.skip_lidars.front() + ": there is no pass folder to skip it in");
  }
  lidars.insert(lidars.end(), config.lidar_files.begin(), config.lidar_files.end());
  checkNames(lidars);
  offsetPorts(lidars, config.port_offset);
  const bool gnss_sink = !config.nmea_pty.empty() || config.nmea_udp;
  if (!config.nmea_log.empty() && !gnss_sink)
    throw InputError("--nmea " + log.string() + ": give --nmea-pty or --nmea-udp to play it");
  if (lidars.empty() && !gnss_sink)
    throw InputError("nothing to play: give a pass folder, --lidar, or --nmea with --nmea-pty / --nmea-udp");
  std::vector<PlayedStream> streams;
  std::vector<LoopedStream::Opener> openers;
  addLidars(std::move(lidars), config, streams, openers);
  if (gnss_sink)
    addGnss(log, config, streams, openers);
  else if (!log.empty())
    plan_.push_back(kGnssStreamName + ": " + log.string() + " not played (no --nmea-pty or --nmea-udp)");
  openStreams(config.loops, streams, openers);
  player_ = std::make_unique<StreamPlayer>(std::move(streams), config.play, config.faults);
}

ReplaySession::~ReplaySession() = default;

// Once, or --loops times on a clock that runs on (every stream moved by the same period: they stay in step).
void ReplaySession::openStreams(std::size_t loops, std::vector<PlayedStream>& streams,
                                const std::vector<LoopedStream::Opener>& openers) {
  if (loops <= 1) {
    for (std::size_t i = 0; i < streams.size(); ++i) streams[i].stream = openers[i]();
    return;
  }
  const double period_s = loopPeriod_s(openers, kLoopGap_s);
  for (std::size_t i = 0; i < streams.size(); ++i) streams[i].stream = std::make_unique<LoopedStream>(openers[i], loops, period_s);
  char line[128];
  std::snprintf(line, sizeof line, "every stream %zu times, each loop %.0f s after the last", loops, period_s);
  plan_.push_back(line);
}

void ReplaySession::addLidars(std::vector<LidarSource> lidars, const ReplayConfig& config,
                              std::vector<PlayedStream>& streams, std::vector<LoopedStream::Opener>& openers) {
  for (auto& lidar : lidars) {
    UdpSinkSettings udp;
    udp.host = config.host;
    udp.label = "udp " + config.host + ":" + portsText(lidar.capture.send_ports);
    sinks_.push_back(std::make_unique<UdpSink>(udp));
    const std::string file = lidar.capture.file.string();
    plan_.push_back(lidar.name + ": " + file + " -> " + sinks_.back()->describe() + " (data/position)");
    openers.push_back([capture = lidar.capture] { return std::make_unique<CaptureStream>(capture); });
    streams.push_back({lidar.name, file, nullptr, {sinks_.back().get()}});
  }
}

void ReplaySession::addGnss(const std::filesystem::path& log, const ReplayConfig& config,
                            std::vector<PlayedStream>& streams, std::vector<LoopedStream::Opener>& openers) {
  if (log.empty()) throw InputError("--nmea-pty / --nmea-udp: no NMEA log to play (give a pass folder or --nmea)");
  if (!(config.gnss_latency_s >= 0.0 && config.gnss_latency_s <= 1.0))  // NaN too
    throw InputError("--gnss-latency-ms: must be in [0, 1000], got " + std::to_string(config.gnss_latency_s * 1e3));
  const double latency_s = config.gnss_latency_s;
  auto first = std::make_shared<std::unique_ptr<NmeaStream>>(std::make_unique<NmeaStream>(log, latency_s));  // read now
  openers.push_back([log, first, latency_s]() -> std::unique_ptr<MessageStream> {
    if (*first) return std::move(*first);
    return std::make_unique<NmeaStream>(log, latency_s);
  });
  PlayedStream gnss{kGnssStreamName, log.string(), nullptr, {}};
  if (!config.nmea_pty.empty()) {
    auto pty = std::make_unique<PtySink>(config.nmea_pty);
    pty_ = pty.get();
    sinks_.push_back(std::move(pty));
    gnss.sinks.push_back(sinks_.back().get());
  }
  if (config.nmea_udp) {
    UdpSinkSettings udp;
    udp.host = config.nmea_udp->host;
    udp.port = config.nmea_udp->port;
    sinks_.push_back(std::make_unique<UdpSink>(udp));
    gnss.sinks.push_back(sinks_.back().get());
  }
  std::string targets;
  for (const auto* sink : gnss.sinks) targets += (targets.empty() ? "" : ", ") + sink->describe();
  const std::string latency =
      latency_s > 0.0 ? ", " + std::to_string(static_cast<int>(std::lround(latency_s * 1e3))) + " ms after their epoch" : "";
  plan_.push_back(kGnssStreamName + ": " + log.string() + " -> " + targets + " (NMEA lines" + latency + ")");
  streams.push_back(std::move(gnss));
}

}  // namespace rivermap::replay
