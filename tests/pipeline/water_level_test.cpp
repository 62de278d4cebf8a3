// The water level measured from the boat (pipeline/pass_water_level): on the first 45 s of tiny's two passes
// (water at 0.0 and 0.3 m in the map frame, which the manifest's gauge value gives exactly), in the easy world
// and in the river profile (waves 0.15 m, fewer water returns, the mounting off by its calibration error), and
// with the gauge wrong by 0.5 m, which the odometry then does not take: its heights stay within the
// measurement's error of those with the right gauge (believing the wrong one made them 0.4 m off).
// What the measurement errs by was checked against the simulator's truth: the RTK FIX heights' own mean error
// over the samples (-2.7 to +0.2 cm on these windows; correlated over seconds, so a longer window helps) plus,
// in the river profile, the LiDAR mounted 2 cm higher than configured (the lever arm is taken as configured):
// river survey -4.0 cm = -2.1 GNSS - 2.0 mounting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "client/pipeline/pass_odometry.hpp"
#include "tests/support/starts_passes.hpp"

namespace rivermap::pipeline {
namespace {

namespace fs = std::filesystem;

struct Case {
  const char* profile;
  const char* pass;
};

fs::path root(const Case& c) {
  return fs::temp_directory_path() / ("rivermap_water_" + std::string(c.profile) + "_" + c.pass + "_" + std::to_string(::getpid()));
}

/// Vertical RMS error of the run against the LiDAR's truth [m].
double verticalRms(const PassOdometryResult& result, const dataset::PassDataset& pass) {
  const Trajectory truth = pass.lidarGroundTruth("vlp32c");
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& pose : result.trajectory) {
    const auto at = std::lower_bound(truth.begin(), truth.end(), pose.stamp_s - 1e-6,
                                     [](const StampedPose& p, double t) { return p.stamp_s < t; });
    if (at == truth.end() || std::abs(at->stamp_s - pose.stamp_s) > 1e-6) continue;
    const double dz = pose.T_map_frame.translation().z() - at->T_map_frame.translation().z();
    sum += dz * dz;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 1e9;
}

class pipeline_water_level : public ::testing::TestWithParam<Case> {
 protected:
  void TearDown() override { fs::remove_all(root(GetParam())); }
};

TEST_P(pipeline_water_level, MeasuredFromTheBoatAndAWrongGaugeChangesNothing) {
  const Case c = GetParam();
  const dataset::PassDataset pass = test::generateScenarioPass(root(c), "tiny", c.pass, 45.0, sim::LidarFormat::kPcd, c.profile);
  const double truth_m = pass.manifest().water_level_m;  // the simulator writes the true level as the gauge's
  PassOdometryConfig config;
  config.odometry.icp.metric = registration::IcpMetric::kPointToPlane;
  const PassOdometryResult right = runPassOdometry(pass, config);
  config.gauge_water_level_m = truth_m + 0.5;
  const PassOdometryResult wrong = runPassOdometry(pass, config);
  config.measure_water_level = false;
  const PassOdometryResult believed = runPassOdometry(pass, config);
  ASSERT_TRUE(right.water_level.start && right.water_level.pass);
  ASSERT_TRUE(wrong.water_level.start);
  const double z_right = verticalRms(right, pass), z_wrong = verticalRms(wrong, pass), z_believed = verticalRms(believed, pass);
  std::printf("[ water ] %s %s: truth %.3f m; measured at the start %.3f m (%zu sweeps, spread %.3f m), over the run %.3f m "
              "(%zu sweeps); heights RMS %.3f m, with the gauge 0.5 m off %.3f m (believing it %.3f m)\n",
              c.profile, c.pass, truth_m, right.water_level.start->level_m, right.water_level.start->samples,
              right.water_level.start->spread_m, right.water_level.pass->level_m, right.water_level.pass->samples, z_right,
              z_wrong, z_believed);
  // Measured within 1.7 cm (easy) and 4.2 cm (river) of the truth, explained above.
  const double tolerance_m = std::string(c.profile) == "easy" ? 0.025 : 0.05;
  EXPECT_NEAR(right.water_level.start->level_m, truth_m, tolerance_m);
  EXPECT_NEAR(right.water_level.pass->level_m, truth_m, tolerance_m);
  EXPECT_DOUBLE_EQ(right.water_level.used_m, truth_m);  // a gauge the measurement confirms is kept
  EXPECT_DOUBLE_EQ(wrong.water_level.used_m, wrong.water_level.start->level_m);  // one it contradicts is not
  // With the gauge replaced, the heights carry the measurement's error: river survey 0.045 against 0.024 m
  // (measured 4 cm low, above), easy and river navigation within 5 mm. Not as good as the true gauge there,
  // but not the 0.4 m that believing a wrong one gives.
  EXPECT_LT(z_wrong, z_right + 0.025);
  EXPECT_GT(z_believed, z_right + 0.05);  // what a wrong gauge did before
}

INSTANTIATE_TEST_SUITE_P(Passes, pipeline_water_level,
                         ::testing::Values(Case{"easy", "survey"}, Case{"easy", "navigation"}, Case{"river", "survey"},
                                           Case{"river", "navigation"}),
                         [](const auto& test_info) { return std::string(test_info.param.profile) + "_" + test_info.param.pass; });

}  // namespace
}  // namespace rivermap::pipeline
