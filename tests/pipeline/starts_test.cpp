// How the positioning starts on passes of the starts scenario (shared/sim/scenarios/starts.json), the
// product's settings (GNSS/SLAM, point-to-plane on planes, the water plane):
//  - a boat leaving its pontoon in RTK FIX (at rest 5 s, then 0.5 m/s^2): no FIX refused and the pose within
//    centimetres from its first sweep, also with the diagonal VLP-16 alone, where the odometry's forward axis
//    barely moves and the wrong-FIX gate used to refuse 215 of 223 FIX sweeps;
//  - a boat already at 8 m/s with no GNSS at all (conventional SLAM in a local frame): the travelled distance
//    right after one second.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "client/pipeline/online_localizer.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "tests/support/starts_passes.hpp"

namespace rivermap::pipeline {
namespace {

class StartsPasses {
 public:
  static const StartsPasses& get() {
    static const StartsPasses passes;
    return passes;
  }
  dataset::PassDataset pontoon, fast;

 private:
  StartsPasses() : pontoon(test::generateStartsPass(root(), "pontoon", 30.0)), fast(test::generateStartsPass(root(), "fast", 4.0)) {}
  ~StartsPasses() { std::filesystem::remove_all(root()); }
  static std::filesystem::path root() {
    return std::filesystem::temp_directory_path() / ("rivermap_starts_" + std::to_string(::getpid()));
  }
};

PassOdometryConfig productConfig(const std::string& lidar = "vlp32c") {
  PassOdometryConfig config;
  config.lidar = lidar;
  config.odometry.icp.metric = registration::IcpMetric::kPointToPlane;  // as the CLIs run it
  return config;
}

struct Errors {
  double worst_m = 0.0, rms_m = 0.0;
};

/// Horizontal error of `trajectory` against the LiDAR's truth (one pose per sweep, the same stamps).
Errors horizontalErrors(const Trajectory& trajectory, const dataset::PassDataset& pass, const std::string& lidar) {
  const Trajectory truth = pass.lidarGroundTruth(lidar);
  Errors e;
  double sum = 0.0;
  for (const auto& pose : trajectory) {
    const auto at = std::lower_bound(truth.begin(), truth.end(), pose.stamp_s - 1e-6,
                                     [](const StampedPose& p, double t) { return p.stamp_s < t; });
    EXPECT_NEAR(at->stamp_s, pose.stamp_s, 1e-6);
    const double d = (pose.T_map_frame.translation() - at->T_map_frame.translation()).head<2>().norm();
    e.worst_m = std::max(e.worst_m, d);
    sum += d * d;
  }
  e.rms_m = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, trajectory.size())));
  return e;
}

std::size_t refusedFixes(const PassOdometryResult& result) {
  return static_cast<std::size_t>(std::count_if(result.frames.begin(), result.frames.end(), [](const FrameLog& f) { return f.fix_refused; }));
}

TEST(pipeline_starts, LeavingThePontoonInRtkFixNoFixIsRefused) {
  const auto& pass = StartsPasses::get().pontoon;
  const PassOdometryResult result = runPassOdometry(pass, productConfig());
  ASSERT_GT(result.frames.size(), 200u);
  // The start waits for a heading: a baseline of 2 m, 3 s after leaving the pontoon.
  EXPECT_GT(result.frames.front().stamp_s - pass.manifest().start_stamp_s, 7.0);
  EXPECT_EQ(refusedFixes(result), 0u);
  const Errors matched = horizontalErrors(result.trajectory, pass, "vlp32c");
  OnlineLocalizerConfig online_config;
  online_config.pass = productConfig();
  OnlineLocalizer online(boatSetupOf(pass, "vlp32c"), online_config);
  Trajectory boat;
  replayPass(pass, "vlp32c", online, 0, 0,
             [&](std::size_t, const OnlineStep& step) { boat.push_back({step.stamp_s, step.T_map_lidar}); });
  const Errors on_board = horizontalErrors(boat, pass, "vlp32c");
  std::printf("[ starts ] pontoon, VLP-32C: as matched worst %.3f m, RMS %.3f m; on board worst %.3f m, RMS %.3f m\n",
              matched.worst_m, matched.rms_m, on_board.worst_m, on_board.rms_m);
  // Measured 0.030 m RMS, worst 0.067 m, for both: RTK FIX itself is 0.021 m per axis (0.03 m RMS).
  EXPECT_LT(matched.rms_m, 0.035);
  EXPECT_LT(matched.worst_m, 0.09);
  EXPECT_LT(on_board.rms_m, 0.035);
  EXPECT_LT(on_board.worst_m, 0.09);
}

TEST(pipeline_starts, LeavingThePontoonOnTheDiagonalLidarAloneNoFixIsRefused) {
  const auto& pass = StartsPasses::get().pontoon;
  const PassOdometryResult result = runPassOdometry(pass, productConfig("vlp16"));
  ASSERT_GT(result.frames.size(), 200u);
  EXPECT_EQ(refusedFixes(result), 0u);
  // Judged while FIX lasts (up to 25.5 s): under the deck a LiDAR that sees only cross sections cannot tell
  // how far it went, and that is not how a start goes wrong.
  Trajectory in_fix;
  for (const auto& pose : result.trajectory)
    if (pose.stamp_s < pass.manifest().start_stamp_s + 25.0) in_fix.push_back(pose);
  const Errors matched = horizontalErrors(in_fix, pass, "vlp16");
  std::printf("[ starts ] pontoon, diagonal VLP-16: as matched worst %.3f m, RMS %.3f m\n", matched.worst_m, matched.rms_m);
  EXPECT_LT(matched.rms_m, 0.05);   // measured 0.041 m
  EXPECT_LT(matched.worst_m, 0.12);  // measured 0.079 m
}

TEST(pipeline_starts, AtEightMetresASecondWithoutGnssTheFirstSecondIsTravelled) {
  const auto& pass = StartsPasses::get().fast;
  PassOdometryConfig config = productConfig();
  config.mode = Mode::kConventional;
  config.ignore_gnss = true;
  const PassOdometryResult result = runPassOdometry(pass, config);
  ASSERT_TRUE(result.local_frame);
  ASSERT_GT(result.trajectory.size(), 30u);
  const Trajectory truth = pass.lidarGroundTruth("vlp32c");
  const auto travelled = [](const Trajectory& t, std::size_t sweeps) {
    double d = 0.0;
    for (std::size_t i = 1; i <= sweeps; ++i) d += (t[i].T_map_frame.translation() - t[i - 1].T_map_frame.translation()).norm();
    return d;
  };
  for (std::size_t sweeps : {10u, 30u}) {
    const double estimated = travelled(result.trajectory, sweeps), actual = travelled(truth, sweeps);
    std::printf("[ starts ] 8 m/s without GNSS: %.2f m of %.2f m in %zu sweeps\n", estimated, actual, sweeps);
    EXPECT_NEAR(estimated / actual, 1.0, 0.02);
  }
  EXPECT_TRUE(result.frames[1].estimate.searched);
}

}  // namespace
}  // namespace rivermap::pipeline
