// The online localizer over the first 20 s of the tiny survey, fed the GNSS log as a boat receives it: without
// corrections it follows the offline GNSS/SLAM pipeline within centimetres (the offline one interpolates
// towards epochs after a sweep, the boat extrapolates from the last two it has); a correction for an old scan
// moves every later pose by the same rigid offset; a far-off correction is refused and changes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "client/pipeline/online_localizer.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "tests/support/tiny_survey.hpp"

namespace rivermap::pipeline {
namespace {

class ShortSurvey {
 public:
  static const ShortSurvey& get() {
    static const ShortSurvey survey;
    return survey;
  }
  dataset::PassDataset pass;

 private:
  ShortSurvey() : pass(generate()) {}
  ~ShortSurvey() { std::filesystem::remove_all(root()); }
  static std::filesystem::path root() {
    return std::filesystem::temp_directory_path() / ("rivermap_online_" + std::to_string(::getpid()));
  }
  static dataset::PassDataset generate() { return test::generateTinySurvey(root(), 20.0); }
};

OnlineLocalizerConfig config() {
  OnlineLocalizerConfig c;
  c.pass.odometry.icp.metric = registration::IcpMetric::kPointToPlane;  // as the CLIs run it
  return c;
}

std::vector<OnlineStep> runOnline(OnlineLocalizer& localizer, const dataset::PassDataset& pass, std::size_t count,
                                  const std::function<void(std::size_t, OnlineLocalizer&)>& between = {}) {
  std::vector<OnlineStep> steps;
  replayPass(pass, "vlp32c", localizer, 0, 0, [&](std::size_t, const OnlineStep& step) {
    if (steps.size() >= count) return;
    steps.push_back(step);
    if (between) between(steps.size(), localizer);
  });
  return steps;
}

OnlineLocalizer localizerFor(const dataset::PassDataset& pass, const OnlineLocalizerConfig& c) {
  return OnlineLocalizer(boatSetupOf(pass, "vlp32c"), c);
}

TEST(pipeline_online_localizer, WithoutCorrectionsItFollowsTheOfflineGnssSlamOnWhatHasArrived) {
  const auto& pass = ShortSurvey::get().pass;
  PassOdometryConfig offline = config().pass;
  const PassOdometryResult reference = runPassOdometry(pass, offline);
  OnlineLocalizer localizer = localizerFor(pass, config());
  const auto steps = runOnline(localizer, pass, reference.trajectory.size());
  ASSERT_EQ(steps.size(), reference.trajectory.size());
  ASSERT_GT(steps.size(), 150u);
  double worst = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_DOUBLE_EQ(steps[i].stamp_s, reference.trajectory[i].stamp_s);  // the same start, sweep for sweep
    const double d = (steps[i].T_map_lidar.translation() - reference.trajectory[i].T_map_frame.translation()).norm();
    worst = std::max(worst, d);
    sum += d;
  }
  // Against the truth, the boat's causal estimate is no worse than the offline one that saw the epochs ahead.
  const Trajectory truth = pass.lidarGroundTruth("vlp32c");
  const auto rms = [&](const auto& poseOf) {
    double s2 = 0.0;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto at = std::lower_bound(truth.begin(), truth.end(), steps[i].stamp_s - 1e-6,
                                       [](const StampedPose& p, double t) { return p.stamp_s < t; });
      const Eigen::Vector3d d = poseOf(i).translation() - at->T_map_frame.translation();
      s2 += d.head<2>().squaredNorm();
    }
    return std::sqrt(s2 / static_cast<double>(steps.size()));
  };
  const double causal_m = rms([&](std::size_t i) { return steps[i].T_map_lidar; });
  const double offline_m = rms([&](std::size_t i) { return reference.trajectory[i].T_map_frame; });
  std::printf("[ online ] causal against offline: mean %.4f m, worst %.4f m over %zu sweeps; against the truth %.4f m "
              "(offline %.4f m)\n", sum / static_cast<double>(steps.size()), worst, steps.size(), causal_m, offline_m);
  EXPECT_LT(sum / static_cast<double>(steps.size()), 0.025);  // measured 0.0185 m
  EXPECT_LT(worst, 0.07);                                     // measured 0.055 m
  EXPECT_LT(causal_m, offline_m + 0.01);
}

// A boat that joins a pass at sweep 120 (12 s, in FLOAT until 15 s) has the log's first epochs too: it starts
// from a baseline of the FIX run that comes back, where it is then (it started 70 m back, at the pass's first
// baseline: the fleet's boat-2), not from the one before the FLOAT.
TEST(pipeline_online_localizer, ABoatJoiningMidPassStartsWhereItIs) {
  const auto& pass = ShortSurvey::get().pass;
  OnlineLocalizer localizer = localizerFor(pass, config());
  const Trajectory truth = pass.lidarGroundTruth("vlp32c");
  std::optional<std::pair<std::size_t, OnlineStep>> first;
  replayPass(pass, "vlp32c", localizer, 120, 60, [&](std::size_t frame, const OnlineStep& step) {
    if (!first) first = std::pair{frame, step};
  });
  ASSERT_TRUE(first.has_value());
  EXPECT_GE(first->first, 150u);  // FIX again from 15.0 s, and 2 m of it
  EXPECT_LE(first->first, 165u);
  EXPECT_LT((first->second.T_map_lidar.translation() - truth[first->first].T_map_frame.translation()).head<2>().norm(), 0.1);
}

// Before the first FIX baseline the boat places nothing; with no GNSS at all it never starts.
TEST(pipeline_online_localizer, NothingIsPlacedBeforeAFixBaseline) {
  const auto& pass = ShortSurvey::get().pass;
  OnlineLocalizer localizer = localizerFor(pass, config());
  io::LidarCloud cloud;
  pass.loadFrame("vlp32c", 0, cloud);
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(localizer.step(cloud, pass.frames("vlp32c")[0].stamp_s + 0.1 * i).has_value());
  EXPECT_FALSE(localizer.started());
}

TEST(pipeline_online_localizer, AnOldCorrectionShiftsTheLaterPosesAndAFarOneIsRefused) {
  const auto& pass = ShortSurvey::get().pass;
  OnlineLocalizer plain = localizerFor(pass, config());
  const auto reference = runOnline(plain, pass, 120);

  // After sweep 100 the server answers for sweep 90: "you were 0.3 m further left".
  OnlineLocalizerConfig wide = config();
  wide.correction.gate_chi2 = 1e9;  // this test is about delay compensation, not the gate
  OnlineLocalizer corrected = localizerFor(pass, wide);
  Eigen::Isometry3d shifted = reference[89].T_map_lidar;
  shifted.translation().y() += 0.3;
  const auto steps = runOnline(corrected, pass, 120, [&](std::size_t done, OnlineLocalizer& l) {
    if (done == 100) {
      EXPECT_EQ(l.corrector().apply(reference[89].stamp_s, shifted, positioning::Matrix6d::Identity() * 1e-12),
                positioning::CorrectionVerdict::kApplied);
    }
  });
  // The next sweep carries the whole shift, or, when an RTK FIX seeds it, the shift less the 30 % blend
  // back towards the antenna.
  const double expected = steps[100].seeded_by_gnss ? 0.3 * (1.0 - config().pass.gnss_blend) : 0.3;
  EXPECT_NEAR(steps[100].T_map_lidar.translation().y() - reference[100].T_map_lidar.translation().y(), expected, 0.02);

  // With the default gate a 5 m jump right after a FIX is refused and changes nothing.
  OnlineLocalizer gated = localizerFor(pass, config());
  Eigen::Isometry3d far = reference[89].T_map_lidar;
  far.translation().x() += 5.0;
  const auto unchanged = runOnline(gated, pass, 120, [&](std::size_t done, OnlineLocalizer& l) {
    if (done == 100) {
      EXPECT_EQ(l.corrector().apply(reference[89].stamp_s, far, positioning::Matrix6d::Identity() * 1e-4),
                positioning::CorrectionVerdict::kRefusedDisagrees);
    }
  });
  for (std::size_t i = 0; i < unchanged.size(); ++i)
    EXPECT_LT((unchanged[i].T_map_lidar.translation() - reference[i].T_map_lidar.translation()).norm(), 1e-9) << i;
}

}  // namespace
}  // namespace rivermap::pipeline
