#pragma once
// What the replay tests share: a short simulated pass kept as captures, the packets of a capture file as the
// player reads them, and LiDAR receivers on loopback (client::sensors::VelodyneUdpSource on ephemeral ports,
// one thread each) that keep every packet with its arrival time on the monotonic clock.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client/replay/capture_stream.hpp"
#include "client/replay/pacer.hpp"
#include "client/replay/replay_sources.hpp"
#include "client/replay/stream_player.hpp"
#include "client/replay/udp_sink.hpp"
#include "client/sensors/velodyne_udp_source.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "tests/support/tiny_survey.hpp"

namespace rivermap::replay::test {

/// The first `seconds` of the tiny survey into root/survey, LiDARs as captures (or none at all).
inline std::filesystem::path generateTinyPass(const std::filesystem::path& root, double seconds, bool capture = true) {
  sim::GenerateOptions options;
  options.lidar_format = sim::LidarFormat::kCapture;
  options.write_lidar = capture;
  return rivermap::test::generateTinySurveyFolder(root, seconds, options);
}

struct Packet {
  double stamp_s = 0.0;  ///< record stamp in the file, or arrival time (monotonic clock) when received
  MessageKind kind = MessageKind::kLidarData;
  std::vector<std::uint8_t> bytes;
  double host_stamp_s = 0.0;  ///< received: the receiver's host (UTC) clock, as VelodyneUdpSource stamps it
};

/// The sensor clock of a data packet (byte 1200) or position packet (byte 198).
inline std::uint32_t stampUs(const Packet& packet) {
  const std::size_t at = packet.kind == MessageKind::kLidarData ? 1200 : 198;
  const auto* p = packet.bytes.data() + at;
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

/// Every packet of a capture, in file order, as CaptureStream reads it.
inline std::vector<Packet> readPackets(const CaptureStreamSettings& settings) {
  CaptureStream stream(settings);
  std::vector<Packet> packets;
  TimedMessage message;
  while (stream.next(message))
    packets.push_back({message.stamp_s, message.kind, {message.data, message.data + message.size}, message.stamp_s});
  return packets;
}

class LoopbackLidar {
 public:
  LoopbackLidar() : source_(settings()) {
    thread_ = std::thread([this] { receive(); });
  }
  ~LoopbackLidar() { stop(); }

  velodyne::VelodynePorts ports() const { return {source_.dataPort(), source_.positionPort()}; }
  /// Waits until nothing has come for `quiet_s`, stops, and gives what arrived, in arrival order.
  std::vector<Packet> take(double quiet_s = 0.3) {
    while (monotonicNow_s() - last_arrival_s_.load() < quiet_s)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop();
    return std::move(packets_);
  }
  const sensors::SourceStats& stats() const { return source_.stats(); }

 private:
  static sensors::UdpSourceSettings settings() {
    sensors::UdpSourceSettings s;
    s.bind_address = "127.0.0.1";
    s.ports = {0, 0};  // ephemeral: parallel tests never clash
    return s;
  }
  void receive() {
    sensors::VelodynePacket packet;
    while (!stop_.load()) {
      if (!source_.next(packet, 0.05)) continue;
      const double now_s = monotonicNow_s();
      const auto kind =
          packet.kind == sensors::PacketKind::kData ? MessageKind::kLidarData : MessageKind::kLidarPosition;
      packets_.push_back({now_s, kind, {packet.data, packet.data + packet.size}, packet.host_stamp_s});
      last_arrival_s_.store(now_s);
    }
  }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }

  sensors::VelodyneUdpSource source_;
  std::vector<Packet> packets_;
  std::atomic<double> last_arrival_s_{monotonicNow_s()};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct LoopbackRun {
  PlayReport report;
  std::vector<std::string> names;             ///< the pass's LiDARs, manifest order
  std::vector<std::vector<Packet>> in_file;   ///< per LiDAR, file order, record stamps
  std::vector<std::vector<Packet>> received;  ///< per LiDAR, arrival order, arrival times
};

/// The pass's captures played by a StreamPlayer to one loopback receiver per LiDAR.
inline LoopbackRun playPassToLoopback(const std::filesystem::path& pass, const PlaySettings& play,
                                      const FaultSettings& faults = {}) {
  PassSources sources = passSources(pass, {});
  LoopbackRun run;
  std::vector<std::unique_ptr<LoopbackLidar>> receivers;
  UdpSink sink(UdpSinkSettings{});
  std::vector<PlayedStream> streams;
  for (auto& lidar : sources.lidars) {
    receivers.push_back(std::make_unique<LoopbackLidar>());
    lidar.capture.send_ports = receivers.back()->ports();
    run.names.push_back(lidar.name);
    run.in_file.push_back(readPackets(lidar.capture));
    streams.push_back(
        {lidar.name, lidar.capture.file.string(), std::make_unique<CaptureStream>(lidar.capture), {&sink}});
  }
  StreamPlayer player(std::move(streams), play, faults);
  std::atomic<bool> stop{false};
  run.report = player.play(stop);
  for (auto& receiver : receivers) run.received.push_back(receiver->take());
  return run;
}

/// The file packet of each received one, found by its sensor clock (unique within a LiDAR's hour): the
/// index into `in_file`, or -1 when none has that stamp.
inline std::vector<long> matchByStamp(const std::vector<Packet>& received, const std::vector<Packet>& in_file,
                                      MessageKind kind) {
  std::map<std::uint32_t, long> by_stamp;
  for (std::size_t i = 0; i < in_file.size(); ++i)
    if (in_file[i].kind == kind) by_stamp[stampUs(in_file[i])] = static_cast<long>(i);
  std::vector<long> match;
  for (const auto& packet : received) {
    if (packet.kind != kind) continue;
    const auto found = by_stamp.find(stampUs(packet));
    match.push_back(found == by_stamp.end() ? -1 : found->second);
  }
  return match;
}

}  // namespace rivermap::replay::test
