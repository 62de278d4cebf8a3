// ScanPreprocessor: invalid points, the height band, the k-point voxel rule against spikes, uniform sampling,
// deskew against a sweep rendered with a known motion, and empty sweeps. Truth comes from how the synthetic
// clouds are built.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <initializer_list>
#include <tuple>

#include "client/odometry/scan_preprocessor.hpp"
#include "tests/support/synthetic_scene.hpp"

namespace rivermap::odometry {
namespace {

using test::Points;

io::LidarPoint at(double x, double y, double z, double t = 0.0) {
  io::LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.t = static_cast<float>(t);
  return p;
}

PreprocessStats run(ScanPreprocessor& pre, const io::LidarCloud& cloud, Points& deskewed, Points& sampled) {
  return pre.process(cloud, Eigen::Isometry3d::Identity(), 0.1, deskewed, sampled);
}

// A wall x = 10.25 (inside a 0.5 m voxel slab), y in [-10, 10], z in [-1.5, 1.5], 1 cm noise across it.
io::LidarCloud wallCloud(int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> y(-10, 10), z(-1.5, 1.5);
  std::normal_distribution<double> noise(0.0, 0.01);
  io::LidarCloud cloud;
  for (int i = 0; i < count; ++i) cloud.push_back(at(10.25 + noise(rng), y(rng), z(rng)));
  return cloud;
}

TEST(odometry_preprocess, DropsNanInfZeroRangeAndOutOfRangePoints) {
  std::mt19937 rng(3);
  io::LidarCloud cloud = wallCloud(500, rng);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const io::LidarCloud bad = {at(nan, 1, 1), at(1, nan, 1), at(1, 1, nan), at(inf, 0, 0), at(0, -inf, 0),
                              at(0, 0, 0),   at(0, 0, 0),   at(1.0, 0.5, 0), at(150, 0, 0)};  // zero, boat, too far
  for (std::size_t i = 0; i < bad.size(); ++i) cloud.insert(cloud.begin() + static_cast<std::ptrdiff_t>(37 * i), bad[i]);
  ScanPreprocessor pre(PreprocessConfig{});
  Points deskewed, sampled;
  const PreprocessStats stats = run(pre, cloud, deskewed, sampled);
  EXPECT_EQ(stats.input, 509u);
  EXPECT_EQ(stats.valid, 500u);
  EXPECT_EQ(deskewed.size(), 500u);
  for (const auto& p : deskewed) {
    ASSERT_TRUE(p.allFinite());
    EXPECT_NEAR(p.x(), 10.25, 0.06);
  }
  for (const auto& p : sampled) ASSERT_TRUE(p.allFinite());
}

TEST(odometry_preprocess, HeightBandKeepsOnlyMinusHalfToHalfMetre) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> r(5, 30), a(-M_PI, M_PI), z(-2, 2);
  io::LidarCloud cloud;
  std::size_t in_band = 0;
  for (int i = 0; i < 20000; ++i) {
    const double range = r(rng), azimuth = a(rng);
    cloud.push_back(at(range * std::cos(azimuth), range * std::sin(azimuth), z(rng)));
    const double zf = cloud.back().z;  // as stored (float)
    in_band += (zf >= -0.5 && zf <= 0.5) ? 1 : 0;
  }
  PreprocessConfig config;
  config.use_height_band = true;
  config.min_points_per_voxel = 1;
  ScanPreprocessor pre(config);
  Points deskewed, sampled;
  const PreprocessStats stats = run(pre, cloud, deskewed, sampled);
  EXPECT_EQ(stats.valid, 20000u);
  EXPECT_EQ(deskewed.size(), 20000u);  // the band selects what is matched, not what is deskewed
  EXPECT_EQ(stats.in_band, in_band);
  ASSERT_GT(sampled.size(), 100u);
  for (const Points* set : std::initializer_list<const Points*>{&pre.representatives(), &sampled, &pre.mapPoints()})
    for (const auto& p : *set) {
      EXPECT_GE(p.z(), -0.5);
      EXPECT_LE(p.z(), 0.5);
    }
  // Without the band, representatives come from all heights.
  ScanPreprocessor all(PreprocessConfig{});
  run(all, cloud, deskewed, sampled);
  EXPECT_TRUE(std::any_of(all.representatives().begin(), all.representatives().end(),
                          [](const Eigen::Vector3d& p) { return std::abs(p.z()) > 1.0; }));
}

TEST(odometry_preprocess, VoxelsWithFewerThanKPointsAreDropped) {
  // 30 voxels of 0.5 m (centres 5 m out, 1 m apart) holding 1, 2 or 3 points each.
  io::LidarCloud cloud;
  for (int v = 0; v < 30; ++v)
    for (int i = 0; i <= v % 3; ++i) cloud.push_back(at(5.25 + v, 0.25 + 0.05 * i, 0.25));
  for (int k = 1; k <= 4; ++k) {
    PreprocessConfig config;
    config.min_points_per_voxel = k;
    ScanPreprocessor pre(config);
    Points deskewed, sampled;
    const PreprocessStats stats = run(pre, cloud, deskewed, sampled);
    EXPECT_EQ(stats.voxels, 30u) << "k=" << k;
    EXPECT_EQ(stats.representatives, static_cast<std::size_t>(std::max(0, 4 - k) * 10)) << "k=" << k;
    EXPECT_EQ(sampled.size(), stats.representatives);
  }
}

// 5 % spike noise: wall returns moved to a random range along their own ray, uniformly in volume (isolated
// spikes), or uniformly in range (dense near the sensor, where two spikes can share a voxel).
struct SpikedWall {
  io::LidarCloud cloud;
  std::size_t spikes = 0;
};
SpikedWall spikedWall(bool uniform_in_volume, std::mt19937& rng) {
  SpikedWall out{wallCloud(24000, rng), 1200};
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<std::size_t> pick(0, out.cloud.size() - 1);
  std::set<std::size_t> spiked;
  while (spiked.size() < out.spikes) spiked.insert(pick(rng));
  for (const std::size_t i : spiked) {
    const double r0 = 2.0, r1 = 100.0, u = unit(rng);
    const double range = uniform_in_volume ? std::cbrt(r0 * r0 * r0 + u * (r1 * r1 * r1 - r0 * r0 * r0)) : r0 + u * (r1 - r0);
    const Eigen::Vector3d ray = Eigen::Vector3d(out.cloud[i].x, out.cloud[i].y, out.cloud[i].z).normalized() * range;
    out.cloud[i] = at(ray.x(), ray.y(), ray.z());
  }
  return out;
}

double offWallFraction(const Points& points) {
  const auto off = std::count_if(points.begin(), points.end(), [](const Eigen::Vector3d& p) { return std::abs(p.x() - 10.25) > 0.3; });
  return static_cast<double>(off) / static_cast<double>(std::max<std::size_t>(1, points.size()));
}

TEST(odometry_preprocess, IsolatedSpikesVanishFromTheRepresentatives) {
  std::mt19937 rng(5);
  const SpikedWall wall = spikedWall(true, rng);
  PreprocessConfig config;  // k = 2
  ScanPreprocessor pre(config);
  Points deskewed, sampled;
  run(pre, wall.cloud, deskewed, sampled);
  std::printf("[ spikes ] isolated: %.2f %% of representatives off the wall\n", 100 * offWallFraction(pre.representatives()));
  EXPECT_LT(offWallFraction(pre.representatives()), 0.005);
  EXPECT_LT(offWallFraction(pre.mapPoints()), 0.005);
  EXPECT_LT(offWallFraction(sampled), 0.005);
  // The wall itself survives: 40 x 6 voxels of 0.5 m, nearly all represented.
  const auto on_wall = std::count_if(pre.representatives().begin(), pre.representatives().end(),
                                     [](const Eigen::Vector3d& p) { return std::abs(p.x() - 10.25) <= 0.3; });
  EXPECT_GE(on_wall, 230);
  EXPECT_LE(on_wall, 240);
  // Control: with k = 1 every spike is a voxel of its own and the representatives are mostly spikes.
  config.min_points_per_voxel = 1;
  ScanPreprocessor keep_all(config);
  run(keep_all, wall.cloud, deskewed, sampled);
  EXPECT_GT(offWallFraction(keep_all.representatives()), 0.5);
}

// The k rule's limit: spikes uniform in range crowd the first metres, where some voxels catch two.
TEST(odometry_preprocess, SpikesUniformInRangeMostlyVanish) {
  std::mt19937 rng(5);
  const SpikedWall wall = spikedWall(false, rng);
  ScanPreprocessor pre(PreprocessConfig{});
  Points deskewed, sampled;
  run(pre, wall.cloud, deskewed, sampled);
  const double fraction = offWallFraction(pre.representatives());
  std::printf("[ spikes ] uniform in range: %.2f %% of representatives off the wall\n", 100 * fraction);
  EXPECT_LT(fraction, 0.05);  // measured 3.2 %, against ~83 % with k = 1
  for (const auto& p : pre.representatives())
    if (std::abs(p.x() - 10.25) > 0.3) EXPECT_LT(p.norm(), 30.0) << "a surviving spike far from the sensor";
}

TEST(odometry_preprocess, UniformSamplingTakesExactlyTheBudgetOrEverything) {
  std::mt19937 rng(6);
  const io::LidarCloud cloud = test::toCloud(test::structuredScene(150.0, rng));
  const auto key = [](const Eigen::Vector3d& p) { return std::make_tuple(p.x(), p.y(), p.z()); };
  PreprocessConfig config;
  config.max_sampled_points = 1000;
  ScanPreprocessor pre(config);
  Points deskewed, sampled;
  const PreprocessStats stats = run(pre, cloud, deskewed, sampled);
  const Points& reps = pre.representatives();
  ASSERT_GT(reps.size(), 2000u);
  EXPECT_EQ(stats.representatives, reps.size());
  ASSERT_EQ(sampled.size(), 1000u);
  EXPECT_EQ(stats.sampled, 1000u);
  std::set<std::tuple<double, double, double>> all, taken;
  for (const auto& p : reps) all.insert(key(p));
  for (const auto& p : sampled) {
    EXPECT_TRUE(all.count(key(p))) << "sampled point is not a representative";
    taken.insert(key(p));
  }
  EXPECT_EQ(taken.size(), 1000u) << "a representative was taken twice";
  // Uniform: near and far keep their share (a random subset, not the first N).
  const auto nearShare = [](const Points& points) {
    const auto near = std::count_if(points.begin(), points.end(), [](const Eigen::Vector3d& p) { return p.norm() < 10.0; });
    return static_cast<double>(near) / static_cast<double>(points.size());
  };
  EXPECT_NEAR(nearShare(sampled), nearShare(reps), 0.05);

  config.max_sampled_points = static_cast<int>(reps.size()) + 500;
  ScanPreprocessor roomy(config);
  run(roomy, cloud, deskewed, sampled);
  ASSERT_EQ(sampled.size(), roomy.representatives().size());
  EXPECT_EQ(sampled, roomy.representatives());
}

// A sensor moving forward at 2.6 m/s while turning 10 deg/s sweeps a wall x = 10 (start frame), firing
// azimuth -180 deg at t = 0 to +180 deg at t = 0.1 s. Ranges carry 3 mm noise.
struct SweptWall {
  io::LidarCloud cloud;
  Points truth;  ///< each point in the frame of the first firing
  Eigen::Isometry3d T_start_end;
};

Eigen::Isometry3d boatAt(double t, double speed, double yaw_rate) {  // exact unicycle arc
  const double yaw = yaw_rate * t;
  return test::pose(speed / yaw_rate * std::sin(yaw), speed / yaw_rate * (1.0 - std::cos(yaw)), 0, 0, 0, yaw);
}

SweptWall sweptWall(std::mt19937& rng) {
  const double speed = 2.6, yaw_rate = 10 * test::kDeg, period = 0.1;
  std::normal_distribution<double> noise(0.0, 0.003);
  SweptWall out;
  out.T_start_end = boatAt(period, speed, yaw_rate);
  for (int column = 0; column < 3600; ++column) {
    const double azimuth = -M_PI + 2 * M_PI * (column + 0.5) / 3600.0, t = period * (column + 0.5) / 3600.0;
    for (int ring = 0; ring < 16; ++ring) {
      const double elevation = (-8.0 + ring) * test::kDeg;
      const Eigen::Vector3d d(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
      const Eigen::Isometry3d T = boatAt(t, speed, yaw_rate);
      const Eigen::Vector3d world_d = T.linear() * d;
      if (world_d.x() < 0.2) continue;  // looking away from the wall
      const double s = (10.0 - T.translation().x()) / world_d.x();
      if (s > 60) continue;
      out.truth.push_back(T.translation() + s * world_d);
      const Eigen::Vector3d measured = (s + noise(rng)) * d;
      out.cloud.push_back(at(measured.x(), measured.y(), measured.z(), t));
    }
  }
  return out;
}

TEST(odometry_preprocess, DeskewWithTheTrueMotionPutsTheSweepBackOnTheWall) {
  std::mt19937 rng(7);
  const SweptWall wall = sweptWall(rng);
  ASSERT_GT(wall.cloud.size(), 10000u);
  Points deskewed, sampled;
  ScanPreprocessor pre(PreprocessConfig{});
  pre.process(wall.cloud, wall.T_start_end, 0.1, deskewed, sampled);
  ASSERT_EQ(deskewed.size(), wall.truth.size());  // order kept, nothing dropped
  double max_error = 0.0, max_off_plane = 0.0;
  for (std::size_t i = 0; i < deskewed.size(); ++i) {
    max_error = std::max(max_error, (deskewed[i] - wall.truth[i]).norm());
    max_off_plane = std::max(max_off_plane, std::abs(deskewed[i].x() - 10.0));
  }
  EXPECT_LT(max_error, 0.01 + 4 * 0.003);
  EXPECT_LT(max_off_plane, 0.01 + 4 * 0.003);

  // Without deskew (identity motion, or deskew switched off) the sweep is smeared by the 0.26 m travelled.
  for (const bool switched_off : {false, true}) {
    PreprocessConfig config;
    config.deskew = !switched_off;
    ScanPreprocessor raw(config);
    raw.process(wall.cloud, switched_off ? wall.T_start_end : Eigen::Isometry3d::Identity(), 0.1, deskewed, sampled);
    double max_off = 0.0, sum_off = 0.0;
    for (const auto& p : deskewed) {
      max_off = std::max(max_off, std::abs(p.x() - 10.0));
      sum_off += std::abs(p.x() - 10.0);
    }
    EXPECT_GT(max_off, 0.15) << (switched_off ? "deskew off" : "identity motion");
    EXPECT_GT(sum_off / static_cast<double>(deskewed.size()), 0.08);
  }
}

TEST(odometry_preprocess, EmptyOrAllInvalidSweepGivesEmptyOutputs) {
  std::mt19937 rng(8);
  ScanPreprocessor pre(PreprocessConfig{});
  Points deskewed, sampled;
  run(pre, wallCloud(2000, rng), deskewed, sampled);  // buffers hold a sweep first
  ASSERT_FALSE(sampled.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const io::LidarCloud& cloud : {io::LidarCloud{}, io::LidarCloud{at(nan, 0, 0), at(0, 0, 0), at(0.5, 0, 0)}}) {
    const PreprocessStats stats = pre.process(cloud, test::pose(0.26, 0, 0, 0, 0, 0.01), 0.1, deskewed, sampled);
    EXPECT_EQ(stats.input, cloud.size());
    EXPECT_EQ(stats.valid, 0u);
    EXPECT_EQ(stats.in_band, 0u);
    EXPECT_EQ(stats.voxels, 0u);
    EXPECT_EQ(stats.representatives, 0u);
    EXPECT_EQ(stats.sampled, 0u);
    EXPECT_TRUE(deskewed.empty());
    EXPECT_TRUE(sampled.empty());
    EXPECT_TRUE(pre.representatives().empty());
    EXPECT_TRUE(pre.mapPoints().empty());
  }
}

}  // namespace
}  // namespace rivermap::odometry
