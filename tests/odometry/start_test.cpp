// How the odometry starts when it does not know how the sensor moves: synthetic scenes (tests/support), the
// sensor already moving along x from the first sweep, the product's matching (point-to-plane on planes, no
// water: these scenes have none). With a structured scene the speed is found from the scans; in a corridor,
// whose walls cannot show motion along them, it is held at the speed over ground that seeds the motion
// model, and without one the odometry says it does not know.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

#include "client/odometry/lidar_odometry.hpp"
#include "tests/support/synthetic_scene.hpp"

namespace rivermap::odometry {
namespace {

OdometryConfig productConfig() {
  OdometryConfig config;
  config.icp = odometryIcpDefaults();
  config.icp.metric = registration::IcpMetric::kPointToPlane;
  return config;
}

struct Voyage {
  std::vector<FrameEstimate> frames;
  double travelled_m = 0.0;  ///< estimated, along the sweeps
};

/// `sweeps` sweeps of `scene` from a sensor moving `step_m` along x per sweep, starting at x = `x0_m`; the
/// scene is sampled afresh for each sweep (a LiDAR never returns the same points twice).
Voyage sail(const std::function<test::Points(std::mt19937&)>& scene, double x0_m, double step_m, int sweeps,
         const Eigen::Isometry3d& seed_motion, const std::optional<AxisSigmas>& seed_sigma) {
  std::mt19937 rng(21);
  LidarOdometry odometry(productConfig());
  odometry.reset(Eigen::Isometry3d::Identity(), seed_motion, seed_sigma);
  Voyage run;
  for (int k = 0; k < sweeps; ++k) {
    const Eigen::Isometry3d T_world_sensor = test::pose(x0_m + k * step_m, 0.0, 0.0, 0.0, 0.0, 0.0);
    test::Points points = scene(rng);
    for (auto& p : points) p = T_world_sensor.inverse() * p;
    run.frames.push_back(odometry.process(test::toCloud(points), 0.1 * k));
    if (k > 0)
      run.travelled_m += (run.frames[k].T_map_lidar.translation() - run.frames[k - 1].T_map_lidar.translation()).norm();
  }
  return run;
}

const auto kStructured = [](std::mt19937& rng) { return test::structuredScene(30.0, rng); };
const auto kCorridor = [](std::mt19937& rng) { return test::corridor(30.0, rng); };

// 12 m/s at 10 Hz, as the real HDL-32E capture of a car at 15 m/s that used to stay at 5 cm in five sweeps.
TEST(odometry_start, ASensorAlreadyMovingIsFoundWithoutAVelocity) {
  const Voyage unknown = sail(kStructured, -12.0, 1.2, 11, Eigen::Isometry3d::Identity(), std::nullopt);
  EXPECT_TRUE(unknown.frames[1].searched);
  EXPECT_GT(unknown.frames[1].guess_sigma_m, 0.5);
  EXPECT_FALSE(unknown.frames[5].searched);  // once the scans have measured the speed, the motion model holds it
  EXPECT_LT(unknown.frames[5].guess_sigma_m, 0.05);
  std::printf("[ start ] unknown velocity: %.2f m of 12.0 m in 1 s\n", unknown.travelled_m);
  EXPECT_NEAR(unknown.travelled_m, 12.0, 0.24);  // within 2 % (the issue asks 5 %); measured 12.00 m
  // An assumed zero (a known standstill) is what stuck: the check above can fail.
  const Voyage assumed_zero = sail(kStructured, -12.0, 1.2, 11, Eigen::Isometry3d::Identity(), productConfig().motion.nominal);
  std::printf("[ start ] assumed zero: %.2f m of 12.0 m in 1 s\n", assumed_zero.travelled_m);
  EXPECT_LT(assumed_zero.travelled_m, 6.0);
}

// 8 m/s in a corridor: nothing in the scans shows motion along it (the x axis is degenerate).
TEST(odometry_start, ADegenerateAxisHoldsTheSpeedOverGround) {
  const Voyage seeded = sail(kCorridor, -10.0, 0.8, 11, test::pose(0.8, 0.0, 0.0, 0.0, 0.0, 0.0),
                          AxisSigmas{0.01, 0.08, 0.03, 0.02, 0.02, 0.05});  // RMC speed, crab allowed for
  EXPECT_TRUE(seeded.frames[5].icp.degeneracy.axis_degenerate[0]);
  std::printf("[ start ] corridor, seeded: %.2f m of 8.0 m in 1 s\n", seeded.travelled_m);
  EXPECT_NEAR(seeded.travelled_m, 8.0, 0.16);  // within 2 %; measured 8.00 m
  // Without a speed nothing can know it: the odometry searches, and keeps saying that it does not know.
  const Voyage unknown = sail(kCorridor, -10.0, 0.8, 11, Eigen::Isometry3d::Identity(), std::nullopt);
  for (std::size_t k = 1; k < unknown.frames.size(); ++k) {
    EXPECT_TRUE(unknown.frames[k].searched) << "sweep " << k;
    EXPECT_GT(unknown.frames[k].guess_sigma_m, 0.9) << "sweep " << k;
  }
}

}  // namespace
}  // namespace rivermap::odometry
