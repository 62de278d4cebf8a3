// The live path on the simulated tiny survey, kept as Velodyne captures: a live boat (the onboard_live_tiny
// fixture: rivermap-fleet --live, the replay's packets and a real gpsd on its pty, at sensor rate, no server)
// - handled every sweep and every GNSS epoch of the pass, each epoch with the log's values (to gpsd's rounding);
// - computed exactly what the recorded path computes from the same events in the same order (its event log
//   replayed with rivermap-client --event-order gives the same trajectory, to the logged digit);
// - tracks like the recorded-pass replay paced by the stamps, which sees each epoch at its stamp, within the
//   spread that the live run's event timing causes (measured below).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "client/onboard/event_log.hpp"
#include "shared/core/child_process.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/section_group.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::onboard {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// tests/onboard's build folder: the tiny capture (tiny_capture/survey) and the live run (live/).
fs::path onboardDir() {
  const char* value = std::getenv("RIVERMAP_ONBOARD_DIR");
  EXPECT_NE(value, nullptr) << "RIVERMAP_ONBOARD_DIR not set (ctest sets it)";
  return value ? fs::path(value) : fs::path();
}

fs::path liveRun() { return onboardDir() / "live"; }
dataset::PassDataset survey() { return dataset::PassDataset::open(onboardDir() / "tiny_capture" / "survey"); }

eval::EvaluationReport evaluate(const dataset::PassDataset& pass, const fs::path& tum) {
  return eval::evaluate(pass.lidarGroundTruth("vlp32c"), io::readTum(tum), pass.labels());
}

/// rivermap-client on the survey with `arguments`, writing `out` (and its logs beside it).
void runRecorded(const dataset::PassDataset& pass, std::vector<std::string> arguments, const fs::path& out) {
  std::vector<std::string> command{std::string(RIVERMAP_BIN_DIR) + "/rivermap-client", pass.folder().string(), "--rate", "0",
                                   "-o", out.string(), "-q", "--dds-profile",
                                   std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/loopback.xml"};
  command.insert(command.end(), arguments.begin(), arguments.end());
  const fs::path log = fs::path(out.string() + ".log");
  ChildProcess client(command, {{"RIVERMAP_DDS_TAG", "onboard-live-" + std::to_string(::getpid())}}, log.string());
  ASSERT_EQ(client.wait(300s), 0) << "see " << log;
}

/// The mode column of a run's <trajectory>.sweeps.csv, one per placed sweep.
std::vector<std::string> sweepModes(const fs::path& tum) {
  std::ifstream in(tum.string() + ".sweeps.csv");
  std::vector<std::string> modes;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    const auto first = line.find(','), second = line.find(',', first + 1);
    modes.push_back(line.substr(first + 1, second - first - 1));
  }
  return modes;
}

TEST(onboard_Live, HandledEverySweepAndEpochOfThePass) {
  const auto pass = survey();
  const auto events = readEventLog(liveRun() / "boat-1.tum.events.csv");
  std::vector<const LoggedEvent*> sweeps, epochs;
  for (const auto& e : events) {
    if (!e.sweep) epochs.push_back(&e);
    else if (e.lidar == "vlp32c") sweeps.push_back(&e);
  }
  ASSERT_FALSE(sweeps.empty());
  ASSERT_FALSE(epochs.empty());
  // Sweeps of the pass from the first one the live boat saw to the pass's end, in order, none twice; a sweep's
  // stamp is its first firing as decoded, within a block of the index's. When scan matching falls behind the
  // runtime drops the oldest waiting sweep (docs/live-boat.md): at most 1 % on this run.
  const auto& frames = pass.frames("vlp32c");
  auto frame = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.stamp_s > sweeps.front()->stamp_s - 1e-4; });
  const auto first = frame;
  for (std::size_t i = 0; i < sweeps.size(); ++i, ++frame) {
    frame = std::find_if(frame, frames.end(), [&](const auto& f) { return f.stamp_s > sweeps[i]->stamp_s - 1e-4; });
    ASSERT_NE(frame, frames.end()) << "sweep " << i << " is after the pass's last, or out of order";
    ASSERT_NEAR(sweeps[i]->stamp_s, frame->stamp_s, 30e-6) << "sweep " << i << " is not one of the pass's";
  }
  const auto whole = static_cast<double>(frames.end() - first);
  EXPECT_GE(static_cast<double>(sweeps.size()), 0.99 * whole) << "of " << whole << " sweeps";
  // Every epoch of the log from the first the boat received to the last sweep, once each, in stamp order, with
  // the log's values (gpsd reports the position to 1e-9 deg, 0.1 mm).
  std::vector<nmea::GnssFix> logged;
  for (const auto& fix : nmea::readNmeaLog(pass.resolve(pass.manifest().gnss.log)))
    if (fix.stamp_s >= epochs.front()->stamp_s - 1e-4 && fix.stamp_s <= sweeps.back()->stamp_s) logged.push_back(fix);
  ASSERT_GE(epochs.size(), logged.size());
  for (std::size_t i = 0; i < logged.size(); ++i) {
    const nmea::GnssFix &got = epochs[i]->fix, &sent = logged[i];
    ASSERT_NEAR(got.stamp_s, sent.stamp_s, 1e-6) << "epoch " << i;
    EXPECT_EQ(got.kind, sent.kind) << "epoch " << i;
    if (!sent.hasPosition()) continue;
    EXPECT_NEAR(got.latitude_deg, sent.latitude_deg, 2e-9) << "epoch " << i;
    EXPECT_NEAR(got.longitude_deg, sent.longitude_deg, 2e-9) << "epoch " << i;
    EXPECT_NEAR(got.sigma_latitude_m, sent.sigma_latitude_m, 1e-3) << "epoch " << i;
  }
}

TEST(onboard_Live, ReplayingItsEventLogReproducesTheLiveRunExactly) {
  const auto pass = survey();
  const fs::path live = liveRun() / "boat-1.tum", replayed = liveRun() / "event_order.tum";
  runRecorded(pass, {"--event-order", (liveRun() / "boat-1.tum.events.csv").string()}, replayed);
  const auto live_poses = io::readTum(live), replayed_poses = io::readTum(replayed);
  ASSERT_FALSE(live_poses.empty());
  ASSERT_EQ(replayed_poses.size(), live_poses.size());
  double worst_m = 0.0;
  for (std::size_t i = 0; i < live_poses.size(); ++i) {
    ASSERT_NEAR(replayed_poses[i].stamp_s, live_poses[i].stamp_s, 1e-6) << "pose " << i;
    worst_m = std::max(worst_m, (replayed_poses[i].T_map_frame.translation() - live_poses[i].T_map_frame.translation()).norm());
  }
  std::printf("live against its event log replayed: %zu poses, worst %.5f m apart\n", live_poses.size(), worst_m);
  EXPECT_LT(worst_m, 2e-4) << "the logs print 0.1 mm";
  EXPECT_EQ(sweepModes(replayed), sweepModes(live)) << "every sweep seeded, guarded or refused alike";
}

TEST(onboard_Live, TracksLikeTheRecordedReplay) {
  const auto pass = survey();
  const auto live = io::readTum(liveRun() / "boat-1.tum");
  ASSERT_FALSE(live.empty());
  // The recorded replay powers on at the live boat's first sweep (its LiDARs came up 3 s after the GNSS).
  const auto& frames = pass.frames("vlp32c");
  const auto first = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.stamp_s > live.front().stamp_s - 1e-4; });
  ASSERT_NE(first, frames.end());
  EXPECT_LT(first->stamp_s - live.front().stamp_s, 0.1) << "the live boat's first sweep is at most a turn before";
  const fs::path recorded = liveRun() / "recorded.tum";
  runRecorded(pass, {"--first", std::to_string(first->index)}, recorded);

  const auto live_report = evaluate(pass, liveRun() / "boat-1.tum"), recorded_report = evaluate(pass, recorded);
  ASSERT_EQ(live_report.sections.size(), recorded_report.sections.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < live_report.sections.size(); ++i) {
    const auto &l = live_report.sections[i], &r = recorded_report.sections[i];
    const std::string name(eval::toString(l.group));
    const std::size_t live_n = l.ate.horizontal_m.count, recorded_n = r.ate.horizontal_m.count;
    if (recorded_n == 0) continue;
    const double live_m = l.ate.horizontal_m.rmse, recorded_m = r.ate.horizontal_m.rmse;
    std::printf("[ %-16s ] live %.4f m, recorded %.4f m (%zu / %zu sweeps)\n", name.c_str(), live_m, recorded_m, live_n, recorded_n);
    // The live boat uses an epoch from when it arrives: gpsd and the epoch's quiet time put it 50 ms after its
    // stamp on a quiet machine and up to 0.6 s after under a loaded test run, where the replay has it at the
    // stamp; a sweep then goes unseeded. Measured over four live runs (one in CI): the long cover's ATE 2.5-4.4
    // cm against the replay's 2.9, the whole pass within 1 cm. The exact comparison is the test above.
    EXPECT_NEAR(live_m, recorded_m, 0.02) << name;
    EXPECT_NEAR(static_cast<double>(live_n), static_cast<double>(recorded_n), 0.01 * static_cast<double>(recorded_n)) << name;
    ++compared;
  }
  EXPECT_GE(compared, 4u) << "all, open sky, short and long cover";
}

}  // namespace
}  // namespace rivermap::onboard
