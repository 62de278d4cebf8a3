// WaterPlaneFinder on synthetic sweeps built here (truth known by construction): a tilted sensor 1.8 m above
// the water, with a pontoon deck beside the boat, a quay wall and range noise.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "shared/registration/water_plane.hpp"

namespace rivermap::registration {
namespace {

constexpr double kHeight = 1.8;  // sensor above the water [m]

struct Scene {
  Eigen::Matrix3d R_level_sensor;  ///< the sensor's attitude (roll, pitch) in the level frame
  std::vector<Eigen::Vector3d> points_sensor;
  Eigen::Vector3d trueUp() const { return R_level_sensor.transpose() * Eigen::Vector3d::UnitZ(); }
};

/// Points given in the level frame (origin at the sensor) are moved into the sensor frame.
Scene scene(double roll_deg, double pitch_deg, bool water, bool pontoon, bool wall, unsigned seed = 7) {
  Scene s;
  s.R_level_sensor = (Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(roll_deg * M_PI / 180, Eigen::Vector3d::UnitX())).toRotationMatrix();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  auto add = [&](const Eigen::Vector3d& level) { s.points_sensor.push_back(s.R_level_sensor.transpose() * level); };
  if (water)  // 200 returns 3.5-12 m around the boat
    for (int i = 0; i < 200; ++i) {
      const double r = 3.5 + 8.5 * unit(rng), a = 2 * M_PI * unit(rng);
      add({r * std::cos(a), r * std::sin(a), -kHeight + noise(rng)});
    }
  if (pontoon)  // a deck 0.25 m above the water on the left, 6-10 m off, with more returns than the water
    for (int i = 0; i < 400; ++i) add({-8 + 16 * unit(rng), 6 + 4 * unit(rng), -kHeight + 0.25 + noise(rng)});
  if (wall)  // a quay wall on the right, from below the water line to 3 m above it
    for (int i = 0; i < 1500; ++i) add({-15 + 30 * unit(rng), -9 + noise(rng), -kHeight - 0.2 + 3.2 * unit(rng)});
  return s;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

TEST(registration_water_plane, RecoversTiltAndHeightBesideAPontoonAndAWall) {
  const Scene s = scene(1.7, -2.2, true, true, true);
  WaterPlaneFinder finder;
  // The prediction is 1 deg off and the sensor sits 3 cm higher than calm.
  const Eigen::Vector3d guess = Eigen::AngleAxisd(1.0 * M_PI / 180, Eigen::Vector3d::UnitX()) * s.trueUp();
  const auto plane = finder.find(s.points_sensor, guess, kHeight - 0.03);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(angleDeg(plane->up_sensor, s.trueUp()), 0.05);
  EXPECT_NEAR(plane->height_m, kHeight, 0.005);
  EXPECT_GE(plane->points, 180u);  // the water's 200, give or take the noise tails
  EXPECT_LE(plane->points, 215u);  // not the pontoon's 400
  EXPECT_LT(plane->rms_m, 0.015);
}

TEST(registration_water_plane, NoWaterNoPlane) {
  WaterPlaneFinder finder;
  const Scene deck_and_wall = scene(0.5, 0.5, false, true, true);
  // The pontoon alone lies 0.25 m above the expected water: outside the height tolerance.
  EXPECT_FALSE(finder.find(deck_and_wall.points_sensor, deck_and_wall.trueUp(), kHeight).has_value());
  EXPECT_FALSE(finder.find({}, Eigen::Vector3d::UnitZ(), kHeight).has_value());
}

TEST(registration_water_plane, RefusesAStripAndBadInput) {
  WaterPlaneFinder finder;
  Scene strip = scene(0.0, 0.0, false, false, false);
  for (int i = 0; i < 100; ++i) strip.points_sensor.push_back({3.0 + 0.08 * i, 0.01 * (i % 3), -kHeight});
  EXPECT_FALSE(finder.find(strip.points_sensor, Eigen::Vector3d::UnitZ(), kHeight).has_value());  // one tilt axis unseen

  const Scene s = scene(0.3, 0.3, true, false, false);
  EXPECT_FALSE(finder.find(s.points_sensor, Eigen::Vector3d::Zero(), kHeight).has_value());
  EXPECT_FALSE(finder.find(s.points_sensor, s.trueUp(), std::numeric_limits<double>::quiet_NaN()).has_value());
  std::vector<Eigen::Vector3d> with_nan = s.points_sensor;
  with_nan.push_back(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  const auto plane = finder.find(with_nan, s.trueUp(), kHeight);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(angleDeg(plane->up_sensor, s.trueUp()), 0.05);
}

TEST(registration_water_plane, TiltBeyondTheToleranceIsRefused) {
  const Scene s = scene(5.0, 0.0, true, false, false);
  WaterPlaneFinder finder;
  EXPECT_FALSE(finder.find(s.points_sensor, Eigen::Vector3d::UnitZ(), kHeight).has_value());  // 5 deg from the guess
  EXPECT_TRUE(finder.find(s.points_sensor, s.trueUp(), kHeight).has_value());
}

}  // namespace
}  // namespace rivermap::registration
