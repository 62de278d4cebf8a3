// Acceptance: the real VLP-16 captures replayed over loopback UDP to the live receiver
// (sensors::VelodyneUdpSource on ephemeral ports) decode to exactly the sweeps readVelodyneSweeps reads from
// the files, and every datagram arrives byte for byte.
//
// The decoder's packet stamps: the packet's own microseconds past the hour on the host clock (VelodyneClock
// kHost), as the file path does. The file path anchors that clock at the capture time of the first data packet;
// the live decode here is anchored at the same instant, so stamps, t and geometry must be identical to the
// bit. A client anchors at its own receive time instead: the second decode does so and differs only by that
// constant (within the 0.24 us that doubles resolve at 1.4e9 s), with the same geometry.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <string>

#include "client/replay/stream_player.hpp"
#include "client/replay/udp_sink.hpp"
#include "shared/velodyne/velodyne_capture.hpp"
#include "shared/velodyne/velodyne_clock.hpp"
#include "tests/replay/replay_test_support.hpp"

namespace rivermap::replay {
namespace {

using namespace velodyne;
const std::string kVelodyne = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/";

VelodyneCalibration calibration() {
  return readVelodyneCalibration(kVelodyne + "params/VLP16db.yaml", VelodyneModel::kVlp16);
}

// The received data packets decoded on the host clock anchored at `anchor_s` (the first packet's host time).
std::vector<Sweep> decodeReceived(const std::vector<test::Packet>& packets, double anchor_s) {
  VelodyneDecoder decoder(VelodyneModel::kVlp16, calibration());
  VelodyneClock clock(LidarClock::kHost, 0.0);
  std::vector<Sweep> sweeps;
  for (const auto& packet : packets) {
    if (packet.kind != MessageKind::kLidarData) continue;
    const double stamp_s = clock.stamp_s(test::stampUs(packet), anchor_s);
    EXPECT_EQ(decoder.addPacket(packet.bytes.data(), packet.bytes.size(), stamp_s, sweeps), PacketStatus::kDecoded);
  }
  decoder.finish(sweeps);
  return sweeps;
}

// Points that differ in any field, bit for bit (t within `t_tolerance_s`).
std::size_t differingPoints(const Sweep& a, const Sweep& b, double t_tolerance_s) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < std::min(a.cloud.size(), b.cloud.size()); ++i) {
    const auto &p = a.cloud[i], &q = b.cloud[i];
    const bool same = p.x == q.x && p.y == q.y && p.z == q.z && p.intensity == q.intensity && p.ring == q.ring &&
                      std::abs(static_cast<double>(p.t) - static_cast<double>(q.t)) <= t_tolerance_s;
    differing += same ? 0 : 1;
  }
  return differing;
}

std::vector<test::Packet> replayToLoopback(const std::string& file, StreamReport& report) {
  test::LoopbackLidar receiver;
  UdpSink sink(UdpSinkSettings{});
  CaptureStreamSettings capture;
  capture.file = file;
  capture.send_ports = receiver.ports();
  std::vector<PlayedStream> streams;
  streams.push_back({"vlp16", file, std::make_unique<CaptureStream>(capture), {&sink}});
  StreamPlayer player(std::move(streams), PlaySettings{}, FaultSettings{});
  std::atomic<bool> stop{false};
  const PlayReport played = player.play(stop);
  report = played.streams.at(0);
  auto received = receiver.take();
  EXPECT_EQ(receiver.stats().wrong_size + receiver.stats().other_traffic, 0u);
  return received;
}

std::vector<test::Packet> ofKind(const std::vector<test::Packet>& packets, MessageKind kind) {
  std::vector<test::Packet> selected;
  for (const auto& packet : packets)
    if (packet.kind == kind) selected.push_back(packet);
  return selected;
}

class replay_RealCapture : public ::testing::TestWithParam<const char*> {};

TEST_P(replay_RealCapture, LiveDecodeEqualsTheFileDecode) {
  const std::string file = kVelodyne + GetParam();
  CaptureResult file_result;
  const std::vector<Sweep> expected = readVelodyneSweeps(file, VelodyneModel::kVlp16, calibration(), {}, &file_result);
  const auto in_file = test::readPackets({file, {0, 0}, {}, {}});
  StreamReport report;
  const auto received = replayToLoopback(file, report);

  // Every datagram, in order, byte for byte (data and position packets reach their own sockets).
  ASSERT_EQ(received.size(), in_file.size());
  for (const MessageKind kind : {MessageKind::kLidarData, MessageKind::kLidarPosition}) {
    const auto got = ofKind(received, kind), want = ofKind(in_file, kind);
    EXPECT_EQ(report.sent[indexOf(kind)], want.size());
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i].bytes, want[i].bytes) << "packet " << i;
  }
  const auto received_data = ofKind(received, MessageKind::kLidarData),
             file_data = ofKind(in_file, MessageKind::kLidarData);
  EXPECT_EQ(file_data.size(), file_result.source.data_packets);
  EXPECT_EQ(in_file.size() - file_data.size(), file_result.source.position_packets);

  // Decoded with the file path's anchor: identical sweeps.
  const auto live = decodeReceived(received, file_data.front().stamp_s);
  ASSERT_EQ(live.size(), expected.size());
  std::size_t points = 0;
  for (std::size_t s = 0; s < expected.size(); ++s) {
    ASSERT_EQ(live[s].cloud.size(), expected[s].cloud.size()) << "sweep " << s;
    EXPECT_EQ(live[s].stamp_s, expected[s].stamp_s);
    EXPECT_EQ(live[s].packets, expected[s].packets);
    EXPECT_EQ(live[s].starts_at_cut, expected[s].starts_at_cut);
    EXPECT_EQ(live[s].ends_at_cut, expected[s].ends_at_cut);
    EXPECT_EQ(differingPoints(live[s], expected[s], 0.0), 0u) << "sweep " << s;
    points += live[s].cloud.size();
  }
  EXPECT_EQ(points, file_result.decoder.points);

  // Decoded as a client does, anchored at its own receive time: shifted stamps, the same points.
  const double shift_s = received_data.front().host_stamp_s - file_data.front().stamp_s;
  const auto client = decodeReceived(received, received_data.front().host_stamp_s);
  ASSERT_EQ(client.size(), expected.size());
  for (std::size_t s = 0; s < expected.size(); ++s) {
    EXPECT_NEAR(client[s].stamp_s - expected[s].stamp_s, shift_s, 1e-6);
    EXPECT_EQ(differingPoints(client[s], expected[s], 1e-6), 0u) << "sweep " << s;
  }
  std::printf("[ %s ] %zu data + %zu position packets replayed; %zu sweeps of %zu + %zu points, identical\n",
              GetParam(), file_data.size(), in_file.size() - file_data.size(), live.size(), live[0].cloud.size(),
              live.size() > 1 ? live[1].cloud.size() : 0u);
}

INSTANTIATE_TEST_SUITE_P(Files, replay_RealCapture, ::testing::Values("vlp16_b.pcap", "vlp16_example.pcap"));

}  // namespace
}  // namespace rivermap::replay
