// The client's live receiver (client/onboard/lidar_receiver: UDP, reordering, the clock, the sweep cut) against
// the file decoder (shared/velodyne): a capture sent by rivermap-replay over loopback at sensor rate must come
// out as exactly the sweeps read from the file, point for point, from the stream's first azimuth cut on (the
// turn in progress when a stream starts is not handed on). On the simulated tiny survey (PPS-locked, UTC
// stamps) and on the shared real VLP-16 captures (no position packets: the host clock, so stamps are
// compared from the first sweep on).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "client/onboard/lidar_receiver.hpp"
#include "shared/core/child_process.hpp"
#include "shared/core/clocks.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_capture.hpp"

namespace rivermap::onboard {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const fs::path kRealVelodyne = fs::path(RIVERMAP_REAL_DATA_DIR) / "velodyne";

/// The sweeps `receiver` hands on while rivermap-replay sends `capture` to it, and for 1.5 s after: a sensor
/// without position packets is taken to run free after a second.
std::vector<LidarSweep> receiveReplayed(LidarReceiver& receiver, const fs::path& capture, const std::string& name) {
  const std::string target =
      capture.string() + ":" + std::to_string(receiver.udp().dataPort()) + ":" + std::to_string(receiver.udp().positionPort());
  ChildProcess replay({std::string(RIVERMAP_BIN_DIR) + "/rivermap-replay", "--lidar", name + "=" + target, "--duration",
                       "2.5", "--start-after", "0.3", "-q"},
                      {});
  std::vector<LidarSweep> received;
  const double until_s = steadySeconds() + 20.0;
  double ended_s = -1.0;
  while (steadySeconds() < until_s && (ended_s < 0.0 || steadySeconds() < ended_s + 1.5)) {
    receiver.poll(0.05, [&](LidarSweep&& sweep) { received.push_back(std::move(sweep)); });
    if (ended_s < 0.0 && !replay.running()) ended_s = steadySeconds();
  }
  EXPECT_EQ(replay.wait(1s), 0) << "rivermap-replay " << capture;
  return received;
}

/// Points that differ between a received sweep and the file's (t to a microsecond, the rest exactly).
std::size_t differingPoints(const io::LidarCloud& received, const io::LidarCloud& expected) {
  std::size_t differing = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto &p = received[i], &q = expected[i];
    const bool same = p.x == q.x && p.y == q.y && p.z == q.z && p.intensity == q.intensity && p.ring == q.ring &&
                      std::abs(p.t - q.t) < 1e-6f;
    differing += same ? 0 : 1;
  }
  return differing;
}

LiveLidarSettings loopbackSettings(const std::string& name, velodyne::VelodyneModel model,
                                   const velodyne::VelodyneCalibration& calibration) {
  LiveLidarSettings settings;
  settings.name = name;
  settings.model = model;
  settings.calibration = calibration;
  settings.udp.bind_address = "127.0.0.1";
  settings.udp.ports = {0, 0};  // ephemeral: no other test can be on them
  return settings;
}

TEST(onboard_LiveDecode, SimulatedCaptureGivesTheSweepsOfThePassFolder) {
  const char* pass_env = std::getenv("RIVERMAP_LIVE_PASS");
  ASSERT_NE(pass_env, nullptr) << "RIVERMAP_LIVE_PASS not set (ctest sets it)";
  const auto pass = dataset::PassDataset::open(pass_env);
  const auto& entry = pass.manifest().lidar("vlp32c");
  const auto model = velodyne::VelodyneModel::kVlp32c;
  LidarReceiver receiver(loopbackSettings("vlp32c", model, velodyne::readVelodyneCalibration(pass.resolve(entry.calibration), model)));
  const auto received = receiveReplayed(receiver, pass.resolve(entry.capture), "vlp32c");
  // 2.5 s at 10 Hz; the last sweep is cut short where --duration stopped the stream: its points are the
  // frame's first ones.
  ASSERT_GE(received.size(), 24u);
  const auto& frames = pass.frames("vlp32c");
  io::LidarCloud expected;
  for (std::size_t s = 0; s < received.size(); ++s) {
    const auto& sweep = received[s];
    const auto frame = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return std::abs(f.stamp_s - sweep.stamp_s) < 1e-6; });
    ASSERT_NE(frame, frames.end()) << "a sweep at " << std::fixed << sweep.stamp_s << " is not one of the pass's";
    pass.loadFrame("vlp32c", frame->index, expected);
    const bool last = s + 1 == received.size();
    if (last) {
      ASSERT_LT(sweep.cloud.size(), expected.size()) << "the last sweep, cut by --duration";
      expected.resize(sweep.cloud.size());
    }
    ASSERT_EQ(sweep.cloud.size(), expected.size()) << "sweep " << frame->index;
    EXPECT_EQ(differingPoints(sweep.cloud, expected), 0u) << "sweep " << frame->index;
  }
  const LidarHealth health = receiver.health();
  EXPECT_TRUE(health.pps_locked);
  EXPECT_EQ(health.packets_lost, 0u);
  EXPECT_EQ(health.clock_jumps, 0u);
}

void expectRealCaptureDecodesAsTheFile(const fs::path& capture) {
  const auto model = velodyne::VelodyneModel::kVlp16;
  const auto calibration = velodyne::readVelodyneCalibration(kRealVelodyne / "params" / "VLP16db.yaml", model);
  std::vector<velodyne::Sweep> from_file;
  for (auto& sweep : velodyne::readVelodyneSweeps(capture, model, calibration))
    if (sweep.starts_at_cut) from_file.push_back(std::move(sweep));  // the live client starts at the first cut
  LidarReceiver receiver(loopbackSettings("vlp16", model, calibration));
  const auto received = receiveReplayed(receiver, capture, "vlp16");
  // The last one ends where the capture does: the receiver hands it on at the silence, as the file decoder
  // does at the end of the file.
  ASSERT_EQ(received.size(), from_file.size());
  ASSERT_FALSE(received.empty());
  for (std::size_t s = 0; s < received.size(); ++s) {
    const auto& expected = from_file[s].cloud;
    ASSERT_EQ(received[s].cloud.size(), expected.size()) << "sweep " << s;
    EXPECT_EQ(differingPoints(received[s].cloud, expected), 0u) << "sweep " << s;
    EXPECT_NEAR(received[s].stamp_s - received.front().stamp_s, from_file[s].stamp_s - from_file.front().stamp_s, 1e-6);
  }
  EXPECT_FALSE(receiver.health().pps_locked);
  EXPECT_EQ(receiver.health().packets_lost, 0u);
}

TEST(onboard_LiveDecode, RealVlp16CaptureExampleGivesTheFileSweeps) {
  expectRealCaptureDecodesAsTheFile(kRealVelodyne / "vlp16_example.pcap");
}

TEST(onboard_LiveDecode, RealVlp16CaptureBGivesTheFileSweeps) { expectRealCaptureDecodesAsTheFile(kRealVelodyne / "vlp16_b.pcap"); }

}  // namespace
}  // namespace rivermap::onboard
