// The online localizer over the first 20 s of the tiny survey: without corrections it is the offline
// GNSS/SLAM pipeline sweep for sweep; a correction for an old scan moves every later pose by the same
// rigid offset; a far-off correction is refused and changes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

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
  io::LidarCloud cloud;
  const auto& frames = pass.frames("vlp32c");
  for (std::size_t i = localizer.firstFrame(); i < frames.size() && steps.size() < count; ++i) {
    pass.loadFrame("vlp32c", i, cloud);
    steps.push_back(localizer.step(cloud, frames[i].stamp_s));
    if (between) between(steps.size(), localizer);
  }
  return steps;
}

TEST(pipeline_online_localizer, WithoutCorrectionsItIsTheOfflineGnssSlamSweepForSweep) {
  const auto& pass = ShortSurvey::get().pass;
  PassOdometryConfig offline = config().pass;
  const PassOdometryResult reference = runPassOdometry(pass, offline);
  OnlineLocalizer localizer(pass, config());
  const auto steps = runOnline(localizer, pass, reference.trajectory.size());
  ASSERT_EQ(steps.size(), reference.trajectory.size());
  ASSERT_GT(steps.size(), 150u);
  double worst = 0.0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    EXPECT_DOUBLE_EQ(steps[i].stamp_s, reference.trajectory[i].stamp_s);
    worst = std::max(worst, (steps[i].T_map_lidar.translation() - reference.trajectory[i].T_map_frame.translation()).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(pipeline_online_localizer, AnOldCorrectionShiftsTheLaterPosesAndAFarOneIsRefused) {
  const auto& pass = ShortSurvey::get().pass;
  OnlineLocalizer plain(pass, config());
  const auto reference = runOnline(plain, pass, 120);

  // After sweep 100 the server answers for sweep 90: "you were 0.3 m further left".
  OnlineLocalizerConfig wide = config();
  wide.correction.gate_chi2 = 1e9;  // this test is about delay compensation, not the gate
  OnlineLocalizer corrected(pass, wide);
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
  OnlineLocalizer gated(pass, config());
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
