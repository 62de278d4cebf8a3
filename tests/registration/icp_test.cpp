// LmedsIcp against a LocalMap of a synthetic structured scene: recovery of a known displacement with both
// metrics, LMedS robustness to outliers, degeneracy remapping in a corridor, and empty inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "shared/registration/lmeds_icp.hpp"
#include "shared/registration/local_map.hpp"
#include "tests/support/synthetic_scene.hpp"

namespace rivermap::registration {
namespace {

using test::kDeg;
using test::Points;

// The true pose of the sensor in the map, and the displacement of the initial guess: 0.3 m and 2 deg.
const Eigen::Isometry3d kTrue = test::pose(2.0, 0.5, 0.1, 0.5 * kDeg, -0.3 * kDeg, 15 * kDeg);
const Eigen::Isometry3d kDisplacement = test::pose(0.2, -0.2, 0.1, 0, 0, 2.0 * kDeg);  // |t| = 0.3 m

LocalMap mapOf(const Points& points_in_map) {
  LocalMap map(LocalMapConfig{});
  map.insert(points_in_map);
  return map;
}

// A scan of `scene` (an independent sampling of the same surfaces) seen from T_map_sensor: points 2..30 m
// away in the sensor frame, 5 mm noise per axis, `count` of them at random.
Points scanOf(const Points& scene, const Eigen::Isometry3d& T_map_sensor, std::size_t count, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.005);
  Points out;
  for (const auto& q : scene) {
    const Eigen::Vector3d p = T_map_sensor.inverse() * q;
    if (p.norm() < 2.0 || p.norm() > 30.0) continue;
    out.push_back(p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  std::shuffle(out.begin(), out.end(), rng);
  if (out.size() > count) out.resize(count);
  return out;
}

struct Errors {
  double translation_m, rotation_deg;
};
Errors errorsOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return {(estimate.translation() - truth.translation()).norm(), test::angleOf(truth.inverse() * estimate) / kDeg};
}

// The scene as two maps: the odometry's default LocalMap (at most 20 points per 1 m voxel, 0.1 m apart) and a
// dense one (400 points, 2 cm apart) that shows what the metric itself achieves.
class IcpScene : public ::testing::TestWithParam<IcpMetric> {
 protected:
  void SetUp() override {
    std::mt19937 rng(21);
    map_ = std::make_unique<LocalMap>(mapOf(test::structuredScene(100.0, rng)));
    LocalMapConfig dense;
    dense.max_points_per_voxel = 400;
    dense.min_point_spacing_m = 0.02;
    dense_map_ = std::make_unique<LocalMap>(dense);
    dense_map_->insert(test::structuredScene(400.0, rng));
    source_ = scanOf(test::structuredScene(40.0, rng), kTrue, 1500, rng);
    ASSERT_EQ(source_.size(), 1500u);
  }
  // Defaults except the iteration budget (6 in the odometry, where the motion model's guess is close: a
  // 0.3 m / 2 deg start needs more) and, unless `prior`, the weak pull towards the guess, which by design
  // biases the result towards the guess.
  IcpConfig config(bool prior) const {
    IcpConfig c;
    c.metric = GetParam();
    c.max_iterations = 30;
    if (!prior) c.prior_information.fill(0.0);
    return c;
  }
  bool pointToPoint() const { return GetParam() == IcpMetric::kPointToPoint; }
  const char* name() const { return pointToPoint() ? "point-to-point" : "point-to-plane"; }
  Errors align(const Points& source, const LocalMap& map, bool prior, IcpResult* out = nullptr) const {
    LmedsIcp icp(config(prior));
    const IcpResult result = icp.align(source, map, kTrue * kDisplacement);
    if (out) *out = result;
    return errorsOf(result.T_map_sensor, kTrue);
  }
  std::unique_ptr<LocalMap> map_, dense_map_;
  Points source_;
};

TEST_P(IcpScene, RecoversAKnownDisplacement) {
  IcpResult result;
  // Point-to-plane reaches the truth on the odometry's own map; point-to-point needs the dense map (on the
  // sparse one its nearest-point residuals of ~0.1 m leave it at a local minimum, bounded below).
  const Errors e = align(source_, pointToPoint() ? *dense_map_ : *map_, false, &result);
  std::printf("[ recovery ] %s, no prior, %s map: %.4f m %.4f deg, %d iterations, inliers %.3f, scale %.4f m\n", name(),
              pointToPoint() ? "dense" : "default", e.translation_m, e.rotation_deg, result.iterations, result.inlier_ratio,
              result.robust_scale_m);
  EXPECT_TRUE(result.converged);
  EXPECT_LT(e.translation_m, 0.01);
  // Measured: point-to-plane 0.3 mm / 0.005 deg; point-to-point 8.5 mm / 0.055 deg (dense map).
  EXPECT_LT(e.rotation_deg, pointToPoint() ? 0.1 : 0.05);
  EXPECT_GT(result.inlier_ratio, 0.8);
  EXPECT_FALSE(result.degeneracy.degenerate());
}

TEST_P(IcpScene, DefaultsOnTheDefaultMapStayClose) {
  const Errors with_prior = align(source_, *map_, true), without = align(source_, *map_, false);
  std::printf("[ recovery ] %s, default map: with prior %.4f m %.4f deg, without %.4f m %.4f deg\n", name(),
              with_prior.translation_m, with_prior.rotation_deg, without.translation_m, without.rotation_deg);
  // Measured: point-to-plane 8.8 mm / 0.063 deg with the prior (6 / 750), 0.6 mm / 0.001 deg without;
  // point-to-point 2.1 cm / 0.24 deg and 0.9 cm / 0.31 deg.
  const double max_m = pointToPoint() ? 0.03 : 0.015, max_deg = pointToPoint() ? 0.4 : 0.1;
  EXPECT_LT(with_prior.translation_m, max_m);
  EXPECT_LT(with_prior.rotation_deg, max_deg);
  EXPECT_LT(without.translation_m, max_m);
  EXPECT_LT(without.rotation_deg, max_deg);
}

TEST_P(IcpScene, LmedsIgnoresTwentyPercentOutliers) {
  std::mt19937 rng(22);
  std::uniform_real_distribution<double> range(2.0, 30.0), unit(-1.0, 1.0);
  Points source = source_;
  std::vector<std::size_t> index(source.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  std::shuffle(index.begin(), index.end(), rng);
  for (std::size_t k = 0; k < source.size() / 5; ++k) {  // 20 %: anywhere in the sensor's range
    Eigen::Vector3d d(unit(rng), unit(rng), 0.3 * unit(rng));
    source[index[k]] = d.normalized() * range(rng);
  }
  IcpResult result;
  const Errors e = align(source, pointToPoint() ? *dense_map_ : *map_, false, &result);
  std::printf("[ outliers ] %s: %.4f m %.4f deg, inliers %.3f\n", name(), e.translation_m, e.rotation_deg, result.inlier_ratio);
  EXPECT_LT(e.translation_m, 0.02);
  EXPECT_LT(e.rotation_deg, 0.1);
  EXPECT_LT(result.inlier_ratio, 0.85);  // the outliers were not taken as inliers wholesale
}

TEST_P(IcpScene, EmptyMapOrSourceReturnsTheGuess) {
  LmedsIcp icp(config(true));
  const Eigen::Isometry3d guess = kTrue * kDisplacement;
  const LocalMap empty(LocalMapConfig{});
  for (const IcpResult& r : {icp.align(source_, empty, guess), icp.align({}, *map_, guess), icp.align({}, empty, guess)}) {
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.inliers, 0u);
    EXPECT_TRUE(r.T_map_sensor.isApprox(guess, 1e-15));
  }
}

INSTANTIATE_TEST_SUITE_P(registration_icp, IcpScene, ::testing::Values(IcpMetric::kPointToPoint, IcpMetric::kPointToPlane),
                         [](const auto& param_info) { return param_info.param == IcpMetric::kPointToPoint ? "PointToPoint" : "PointToPlane"; });

// A corridor (walls y = +-6 along x, no floor): x is unobservable. The guess is 0.3 m off along x and 0.2 m
// along y; with remapping x stays where the guess put it and y is corrected.
// planes_only (the odometry's setting): point-to-plane leaves out the pairs whose map point has no plane
// (edges, poles, sparse voxels), still reaches the truth, and point-to-point ignores the flag.
TEST_P(IcpScene, PlanesOnlyLeavesOutPairsWithoutAPlane) {
  IcpConfig with = config(false), without = config(false);
  with.planes_only = true;
  const IcpResult a = LmedsIcp(with).align(source_, *map_, kTrue * kDisplacement);
  const IcpResult b = LmedsIcp(without).align(source_, *map_, kTrue * kDisplacement);
  MapNeighbor neighbor;
  std::size_t planar = 0, found = 0;
  for (const auto& p : source_) {
    if (!map_->nearest(a.T_map_sensor * p, neighbor)) continue;
    ++found;
    planar += neighbor.normal.isZero() ? 0 : 1;
  }
  std::printf("[ planes only ] %s: %zu / %zu pairs (%zu of %zu near points on planes)\n", name(), a.correspondences,
              b.correspondences, planar, found);
  if (pointToPoint()) {
    EXPECT_EQ(a.correspondences, b.correspondences);
    EXPECT_TRUE(a.T_map_sensor.isApprox(b.T_map_sensor, 1e-12));
    return;
  }
  ASSERT_LT(planar, found) << "the scene must have map points without a plane for this test to mean anything";
  EXPECT_LT(a.correspondences, b.correspondences);
  EXPECT_NEAR(static_cast<double>(a.correspondences), static_cast<double>(planar), 0.02 * static_cast<double>(found));
  const Errors e = errorsOf(a.T_map_sensor, kTrue);
  EXPECT_LT(e.translation_m, 0.01);
  EXPECT_LT(e.rotation_deg, 0.05);
}

TEST(registration_icp, CorridorHoldsXAtTheGuessAndCorrectsY) {
  std::mt19937 rng(23);
  const LocalMap map = mapOf(test::corridor(100.0, rng));
  const Eigen::Isometry3d truth = test::pose(1.0, 0.3, 0.0, 0, 0, 0);
  const Points source = scanOf(test::corridor(40.0, rng), truth, 1500, rng);
  const Eigen::Isometry3d guess = truth * test::pose(0.3, 0.2, 0, 0, 0, 0);
  for (const IcpMetric metric : {IcpMetric::kPointToPoint, IcpMetric::kPointToPlane}) {
    IcpConfig c;
    c.metric = metric;
    c.max_iterations = 30;
    LmedsIcp icp(c);
    const IcpResult result = icp.align(source, map, guess);
    const Eigen::Vector3d t = result.T_map_sensor.translation();
    std::printf("[ corridor ] metric %d: x - guess %.4f m, y - true %.4f m, degenerate %d%d%d%d%d%d\n",
                static_cast<int>(metric), t.x() - guess.translation().x(), t.y() - truth.translation().y(),
                result.degeneracy.axis_degenerate[0], result.degeneracy.axis_degenerate[1], result.degeneracy.axis_degenerate[2],
                result.degeneracy.axis_degenerate[3], result.degeneracy.axis_degenerate[4], result.degeneracy.axis_degenerate[5]);
    EXPECT_TRUE(result.degeneracy.axis_degenerate[0]);
    EXPECT_FALSE(result.degeneracy.axis_degenerate[1]);
    EXPECT_NEAR(t.x(), guess.translation().x(), 0.005) << "metric " << static_cast<int>(metric);
    EXPECT_NEAR(t.y(), truth.translation().y(), 0.01) << "metric " << static_cast<int>(metric);
    EXPECT_NEAR(t.z(), truth.translation().z(), 0.01);  // z is free too and was not displaced: it stays
    EXPECT_LT(test::angleOf(truth.inverse() * result.T_map_sensor) / kDeg, 0.1);
  }
}

}  // namespace
}  // namespace rivermap::registration
