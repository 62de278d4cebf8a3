// LidarOdometry over the first 15 s of the tiny survey (open sky, then a monotonous revetment), generated once
// per test program with LiDAR. Started at the ground truth's first pose with the true motion per sweep, as
// conventional SLAM (no GNSS at all). Robustness: spike noise, an empty sweep, NaN points.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include "client/odometry/lidar_odometry.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "tests/support/tiny_survey.hpp"

namespace rivermap::odometry {
namespace {

constexpr double kPassSeconds = 15.0;

class ShortPass {
 public:
  static const ShortPass& get() {
    static const ShortPass pass;
    return pass;
  }
  dataset::PassDataset dataset;
  Trajectory truth;  ///< T_map_vlp32c per sweep

 private:
  ShortPass() : dataset(generate()) { truth = dataset.lidarGroundTruth("vlp32c"); }
  ~ShortPass() { std::filesystem::remove_all(root()); }
  static std::filesystem::path root() {
    return std::filesystem::temp_directory_path() / ("rivermap_odometry_" + std::to_string(::getpid()));
  }
  static dataset::PassDataset generate() { return test::generateTinySurvey(root(), kPassSeconds); }
};

struct OdometryRun {
  std::vector<FrameEstimate> frames;
  std::vector<double> horizontal_error_m;  ///< per frame, against the truth
  double final_error_m = 0.0, max_error_m = 0.0;
};

using CloudEdit = std::function<void(std::size_t frame, io::LidarCloud&)>;

OdometryConfig odometryConfig() {
  OdometryConfig config;  // the library's defaults: point-to-point, remapping on, no level prior
  config.sweep_duration_s = 1.0 / ShortPass::get().dataset.manifest().lidar("vlp32c").rate_hz;
  return config;
}

/// As the pass pipeline runs it: point-to-plane on planes, the level prior (water level and mounting height
/// from the manifest).
OdometryConfig levelledConfig(bool water_plane) {
  OdometryConfig config = odometryConfig();
  config.icp = odometryIcpDefaults();
  config.icp.metric = registration::IcpMetric::kPointToPlane;
  const auto& manifest = ShortPass::get().dataset.manifest();
  config.icp.level_prior = true;
  levelOnWater(config, manifest.water_level_m, manifest.lidar("vlp32c").T_body_sensor.translation().z());
  config.water_plane = water_plane;
  return config;
}

OdometryRun runOdometry(const CloudEdit& edit = {}, const OdometryConfig& config = odometryConfig()) {
  const ShortPass& pass = ShortPass::get();
  const auto& frames = pass.dataset.frames("vlp32c");
  const Trajectory& truth = pass.truth;
  EXPECT_EQ(frames.size(), truth.size());
  EXPECT_GE(frames.size(), 140u);
  LidarOdometry odometry(config);
  // The true motion, known as well as a running odometry knows its own.
  odometry.reset(truth[0].T_map_frame, truth[0].T_map_frame.inverse() * truth[1].T_map_frame, config.motion.nominal);
  OdometryRun run;
  io::LidarCloud cloud;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pass.dataset.loadFrame("vlp32c", i, cloud);
    if (edit) edit(i, cloud);
    run.frames.push_back(odometry.process(cloud, frames[i].stamp_s));
    const double e = (run.frames.back().T_map_lidar.translation() - truth[i].T_map_frame.translation()).head<2>().norm();
    run.horizontal_error_m.push_back(e);
    run.max_error_m = std::max(run.max_error_m, e);
  }
  run.final_error_m = run.horizontal_error_m.back();
  return run;
}

const OdometryRun& cleanRun() {
  static const OdometryRun run = runOdometry();
  return run;
}

double travelled() {
  const Trajectory& t = ShortPass::get().truth;
  double d = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) d += (t[i].T_map_frame.translation() - t[i - 1].T_map_frame.translation()).norm();
  return d;
}

TEST(odometry_pipeline, FinalHorizontalErrorAfterFifteenSecondsIsBounded) {
  const OdometryRun& run = cleanRun();
  std::printf("[ pipeline ] clean: %.1f m travelled, final horizontal error %.3f m, max %.3f m\n", travelled(),
              run.final_error_m, run.max_error_m);
  EXPECT_GT(travelled(), 30.0);
  // Measured 0.73 m final, 0.93 m max over 39.6 m (conventional SLAM, library defaults: point-to-point, no
  // level prior): drift, bounded at ~2.5 %. With the motion model on the last two sweeps it was 0.42 / 0.66 m
  // here, but far worse on the demo passes (docs/odometry.md); this one 15 s stretch is chaotic.
  EXPECT_LT(run.final_error_m, 1.00);
  EXPECT_LT(run.max_error_m, 1.30);
  std::size_t matched = 0;
  for (std::size_t i = 1; i < run.frames.size(); ++i) matched += run.frames[i].matched ? 1 : 0;
  EXPECT_EQ(matched, run.frames.size() - 1);  // every sweep after the first is matched
  EXPECT_FALSE(run.frames.front().matched);
}

/// RMS over the run of the angle between the estimated and the true up axis of the sensor [deg].
double tiltErrorRmsDeg(const OdometryRun& run) {
  const Trajectory& truth = ShortPass::get().truth;
  double sum = 0.0;
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    const Eigen::Vector3d up_est = run.frames[i].T_map_lidar.linear().col(2), up_true = truth[i].T_map_frame.linear().col(2);
    const double angle = std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0));
    sum += angle * angle;
  }
  return std::sqrt(sum / static_cast<double>(run.frames.size())) * 180.0 / M_PI;
}

// The boat rolls and pitches with the waves (+-2.6 deg). Along walls scan matching barely sees it and the
// level prior only holds the calm attitude; the water plane of each sweep shows it.
TEST(odometry_pipeline, WaterPlaneTracksRollAndPitch) {
  const OdometryRun calm = runOdometry({}, levelledConfig(false));
  const OdometryRun water = runOdometry({}, levelledConfig(true));
  const Trajectory& truth = ShortPass::get().truth;
  const double water_level_m = ShortPass::get().dataset.manifest().water_level_m;
  std::size_t found = 0, plane_ok = 0;
  for (std::size_t i = 0; i < water.frames.size(); ++i) {
    const auto& plane = water.frames[i].water;
    if (!plane) continue;
    ++found;
    // The plane itself against the truth: the sensor's height above the water and the up axis it sees.
    const Eigen::Vector3d up_true = truth[i].T_map_frame.linear().transpose() * Eigen::Vector3d::UnitZ();
    const double height_true = truth[i].T_map_frame.translation().z() - water_level_m;
    const double angle_deg = std::acos(std::clamp(plane->up_sensor.dot(up_true), -1.0, 1.0)) * 180.0 / M_PI;
    plane_ok += std::abs(plane->height_m - height_true) < 0.02 && angle_deg < 0.1 ? 1 : 0;
  }
  const double calm_deg = tiltErrorRmsDeg(calm), water_deg = tiltErrorRmsDeg(water);
  std::printf("[ pipeline ] tilt error RMS: level prior %.3f deg, with the water plane %.3f deg (found in %zu of %zu sweeps); "
              "max horizontal error %.3f / %.3f m\n", calm_deg, water_deg, found, water.frames.size(), calm.max_error_m, water.max_error_m);
  EXPECT_GE(found, water.frames.size() * 9 / 10);
  EXPECT_EQ(plane_ok, found);
  EXPECT_LT(water_deg, 0.15);
  EXPECT_GT(calm_deg, 3.0 * water_deg);
  EXPECT_LT(water.max_error_m, 0.30);  // measured 0.155 m (0.179 m with the calm prior alone)
}

// 5 % of each sweep's returns become spikes: the same ray at a random range.
TEST(odometry_pipeline, FivePercentSpikeNoiseKeepsTheErrorBounded) {
  std::mt19937 rng(31);
  const OdometryRun run = runOdometry([&](std::size_t, io::LidarCloud& cloud) {
    std::uniform_real_distribution<double> unit(0.0, 1.0), range(1.0, 150.0);
    for (auto& p : cloud) {
      if (unit(rng) >= 0.05) continue;
      const Eigen::Vector3f ray = Eigen::Vector3f(p.x, p.y, p.z).normalized() * static_cast<float>(range(rng));
      if (!ray.allFinite()) continue;
      p.x = ray.x(), p.y = ray.y(), p.z = ray.z();
    }
  });
  std::printf("[ pipeline ] 5%% spikes: final horizontal error %.3f m, max %.3f m (clean %.3f m)\n", run.final_error_m,
              run.max_error_m, cleanRun().final_error_m);
  // Measured 0.86 m final, 1.09 m max (clean 0.73 m).
  EXPECT_LT(run.final_error_m, 1.2);
  EXPECT_LT(run.max_error_m, 1.5);
}

TEST(odometry_pipeline, EmptySweepContinuesOnTheMotionModel) {
  constexpr std::size_t kEmpty = 70;
  const OdometryRun run = runOdometry([](std::size_t i, io::LidarCloud& cloud) {
    if (i == kEmpty) cloud.clear();
  });
  const ShortPass& pass = ShortPass::get();
  const FrameEstimate& gap = run.frames[kEmpty];
  EXPECT_FALSE(gap.matched);
  EXPECT_EQ(gap.preprocess.input, 0u);
  EXPECT_TRUE(gap.T_map_lidar.isApprox(gap.initial_guess, 1e-12));
  // The guess is the constant-velocity extrapolation of the mean motion over the window before it.
  const std::size_t window = static_cast<std::size_t>(odometryConfig().motion_window_sweeps);
  const FrameEstimate& first = run.frames[kEmpty - window];
  const FrameEstimate& last = run.frames[kEmpty - 1];
  const Eigen::Vector3d expected = last.T_map_lidar.translation() +
                                   (last.T_map_lidar.translation() - first.T_map_lidar.translation()) *
                                       ((gap.stamp_s - last.stamp_s) / (last.stamp_s - first.stamp_s));
  EXPECT_LT((gap.T_map_lidar.translation() - expected).norm(), 0.01);
  EXPECT_LT(run.horizontal_error_m[kEmpty], run.horizontal_error_m[kEmpty - 1] + 0.05);
  EXPECT_TRUE(run.frames[kEmpty + 1].matched);
  EXPECT_EQ(run.frames.size(), pass.truth.size());
  std::printf("[ pipeline ] empty sweep %zu: error there %.3f m, final %.3f m (clean %.3f m)\n", kEmpty,
              run.horizontal_error_m[kEmpty], run.final_error_m, cleanRun().final_error_m);
  EXPECT_LT(run.final_error_m, 1.00);  // measured 0.77 m (clean 0.73 m)
}

// NaN, infinite and zero-range points are dropped before anything stateful: the trajectory is unchanged.
TEST(odometry_pipeline, NanPointsAreIgnored) {
  std::mt19937 rng(32);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const OdometryRun run = runOdometry([&](std::size_t, io::LidarCloud& cloud) {
    std::uniform_int_distribution<std::size_t> where(0, cloud.size());
    for (int k = 0; k < 2000; ++k) {
      io::LidarPoint bad;
      bad.x = k % 3 == 0 ? nan : 0.0f;
      bad.y = k % 3 == 1 ? inf : 0.0f;
      bad.z = k % 5 == 0 ? nan : 0.0f;
      cloud.insert(cloud.begin() + static_cast<std::ptrdiff_t>(where(rng)), bad);
    }
  });
  const OdometryRun& clean = cleanRun();
  ASSERT_EQ(run.frames.size(), clean.frames.size());
  for (std::size_t i = 0; i < run.frames.size(); ++i) {
    EXPECT_EQ(run.frames[i].preprocess.input, clean.frames[i].preprocess.input + 2000);
    EXPECT_EQ(run.frames[i].preprocess.valid, clean.frames[i].preprocess.valid);
    ASSERT_TRUE(run.frames[i].T_map_lidar.matrix().allFinite()) << "frame " << i;
    EXPECT_TRUE(run.frames[i].T_map_lidar.isApprox(clean.frames[i].T_map_lidar, 1e-9)) << "frame " << i;
  }
  EXPECT_NEAR(run.final_error_m, clean.final_error_m, 1e-6);
}

}  // namespace
}  // namespace rivermap::odometry
