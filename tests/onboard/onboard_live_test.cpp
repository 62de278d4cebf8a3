// The live path against the recorded one on the same simulated tiny survey, kept as Velodyne captures: a live
// boat (the onboard_live_tiny fixture: rivermap-fleet --live, the replay's packets and a real gpsd on its pty, at
// sensor rate) tracks like the recorded-pass replay that powers on at the same sweep: horizontal ATE within 1 cm
// of it in every section kind, and as many sweeps placed in each.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "shared/core/child_process.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/section_group.hpp"
#include "shared/io/tum_trajectory.hpp"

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

eval::EvaluationReport evaluate(const dataset::PassDataset& pass, const fs::path& tum) {
  return eval::evaluate(pass.lidarGroundTruth("vlp32c"), io::readTum(tum), pass.labels());
}

TEST(onboard_Live, TracksLikeTheRecordedReplay) {
  const fs::path run = onboardDir() / "live";
  const auto pass = dataset::PassDataset::open(onboardDir() / "tiny_capture" / "survey");
  const auto live = io::readTum(run / "boat-1.tum");
  ASSERT_FALSE(live.empty());
  // The recorded replay powers on at the live boat's first whole sweep: its LiDARs came up 3 s after the
  // GNSS, mid-turn, and the live boat's first sweep is that partial turn (no frame of the pass starts there).
  const auto& frames = pass.frames("vlp32c");
  const auto first = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.stamp_s > live.front().stamp_s - 1e-4; });
  ASSERT_NE(first, frames.end());
  EXPECT_LT(first->stamp_s - live.front().stamp_s, 0.1) << "the live boat's first sweep is at most a turn before";
  const fs::path recorded = run / "recorded.tum";
  ChildProcess client({std::string(RIVERMAP_BIN_DIR) + "/rivermap-client", pass.folder().string(), "--rate", "0", "--first",
                       std::to_string(first->index), "-o", recorded.string(), "-q", "--dds-profile",
                       std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/loopback.xml"},
                      {{"RIVERMAP_DDS_TAG", "onboard-live-" + std::to_string(::getpid())}}, (run / "recorded.log").string());
  ASSERT_EQ(client.wait(300s), 0) << "see " << run / "recorded.log";

  const auto live_report = evaluate(pass, run / "boat-1.tum"), recorded_report = evaluate(pass, recorded);
  ASSERT_EQ(live_report.sections.size(), recorded_report.sections.size());
  std::size_t compared = 0;
  for (std::size_t i = 0; i < live_report.sections.size(); ++i) {
    const auto &l = live_report.sections[i], &r = recorded_report.sections[i];
    const std::string name(eval::toString(l.group));
    const std::size_t live_n = l.ate.horizontal_m.count, recorded_n = r.ate.horizontal_m.count;
    if (recorded_n == 0) continue;
    const double live_m = l.ate.horizontal_m.rmse, recorded_m = r.ate.horizontal_m.rmse;
    std::printf("[ %-16s ] live %.4f m, recorded %.4f m (%zu / %zu sweeps)\n", name.c_str(), live_m, recorded_m, live_n, recorded_n);
    EXPECT_NEAR(live_m, recorded_m, 0.01) << name;
    EXPECT_NEAR(static_cast<double>(live_n), static_cast<double>(recorded_n), 0.01 * static_cast<double>(recorded_n)) << name;
    ++compared;
  }
  EXPECT_GE(compared, 4u) << "all, open sky, short and long cover";
}

}  // namespace
}  // namespace rivermap::onboard
