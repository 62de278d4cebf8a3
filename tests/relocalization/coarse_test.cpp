// The coarse branch and bound against an exhaustive evaluation of every leaf of the same window (it must
// find the best score: its bounds may never prune the optimum), and the distinct-peak search.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "server/relocalization/coarse_matcher.hpp"
#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/scan_selection.hpp"
#include "tests/relocalization/synthetic_river.hpp"
#include "tests/support/synthetic_scene.hpp"

namespace rivermap::relocalization {
namespace {

using test::kDeg;

struct Scene {
  InMemoryTiles tiles{test::riverGeometry()};
  TileSet set;
  std::vector<Eigen::Vector2d> level_xy;
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
};

Scene sceneAt(double x, double yaw_deg) {
  Scene scene;
  const auto river = test::makeRiver(true);
  scene.tiles = InMemoryTiles::fromPoints(test::riverMap(river), test::riverGeometry(), map_store::MapTileConfig{});
  std::vector<std::shared_ptr<const map_store::MapTile>> list;
  scene.tiles.tilesIn({-200, -200}, {400, 400}, list);
  scene.set.assign(list);
  scene.truth = test::pose(x, 24.0, 2.0, 0.0, 0.0, yaw_deg * kDeg);
  ScanSelector selector(ScanSelectionConfig{});
  selector.select(test::riverScan(river, scene.truth, 9), scene.truth, test::kBandMin, test::kBandMax);
  scene.level_xy = selector.levelXy();
  return scene;
}

// One point per grid cell (as the matcher decimates), at most `limit`: the matcher then scores exactly these.
std::vector<Eigen::Vector2d> decimated(const std::vector<Eigen::Vector2d>& points, double resolution_m, std::size_t limit) {
  std::map<std::pair<std::int64_t, std::int64_t>, Eigen::Vector2d> cells;
  for (const auto& p : points)
    if (p.norm() < 80.0)
      cells.emplace(std::make_pair(static_cast<std::int64_t>(std::floor(p.x() / resolution_m)),
                                   static_cast<std::int64_t>(std::floor(p.y() / resolution_m))), p);
  std::vector<Eigen::Vector2d> out;
  for (const auto& [cell, p] : cells)
    if (out.size() < limit) out.push_back(p);
  return out;
}

TEST(relocalization_coarse, BranchAndBoundFindsTheExhaustiveOptimum) {
  Scene scene = sceneAt(70.0, 5.0);
  const double r = scene.set.gridResolution_m();
  const auto points = decimated(scene.level_xy, r, 300);
  ASSERT_EQ(points.size(), 300u);
  CoarseConfig config;
  config.max_points = points.size();
  CoarseMatcher matcher(config);
  const CoarseWindow window{Eigen::Vector3d(70.6, 23.7, 8.0 * kDeg), Eigen::Vector3d(1.5, 1.5, 6.0 * kDeg)};
  const CoarsePeak peak = matcher.search(points, window, scene.set);
  ASSERT_TRUE(peak.found);
  // Every leaf of the same lattice (offsets of one cell from the window's corner, the matcher's yaw steps).
  const auto& stats = matcher.stats();
  ASSERT_GT(stats.yaw_steps, 10u);
  const int half_yaw = static_cast<int>(stats.yaw_steps / 2);
  const int offsets = static_cast<int>(std::floor(2.0 * 1.5 / r)) + 1;
  double best = 0.0;
  for (int j = -half_yaw; j <= half_yaw; ++j)
    for (int ox = 0; ox < offsets; ++ox)
      for (int oy = 0; oy < offsets; ++oy) {
        const Eigen::Vector3d pose(window.center.x() - 1.5 + ox * r, window.center.y() - 1.5 + oy * r,
                                   window.center.z() + j * stats.angular_step_rad);
        best = std::max(best, CoarseMatcher::scoreAt(points, pose, scene.set));
      }
  // Equal up to the rounding of a cell boundary here and there (a point is 1/300 of the score).
  EXPECT_GE(peak.score, best - 0.004);
  EXPECT_NEAR(CoarseMatcher::scoreAt(points, peak.pose, scene.set), peak.score, 0.004);
  EXPECT_LT(stats.nodes_scored, static_cast<std::size_t>(stats.yaw_steps * offsets * offsets / 4));  // it pruned
  // And the peak is within the fine stage's reach of the truth.
  EXPECT_LT((peak.pose.head<2>() - scene.truth.translation().head<2>()).norm(), 0.5);
  EXPECT_LT(std::abs(peak.pose.z() - 5.0 * kDeg), 0.5 * kDeg);
  EXPECT_GT(peak.score, 0.7);
}

TEST(relocalization_coarse, TenMetresAndThirtyDegreesAreSearched) {
  Scene scene = sceneAt(100.0, -3.0);
  CoarseMatcher matcher{CoarseConfig{}};
  const CoarseWindow window{Eigen::Vector3d(92.0, 29.0, 25.0 * kDeg), Eigen::Vector3d(10.0, 10.0, 30.0 * kDeg)};
  const CoarsePeak peak = matcher.search(scene.level_xy, window, scene.set);
  ASSERT_TRUE(peak.found);
  EXPECT_LT((peak.pose.head<2>() - scene.truth.translation().head<2>()).norm(), 0.4);
  EXPECT_LT(std::abs(peak.pose.z() + 3.0 * kDeg), 0.5 * kDeg);
  // The best distinct peak lies outside the excluded neighbourhood of the first.
  const CoarsePeak other = matcher.distinctPeak({peak.pose}, 0.3, scene.set);
  if (other.found) {
    const bool apart = (other.pose.head<2>() - peak.pose.head<2>()).cwiseAbs().maxCoeff() > CoarseConfig{}.distinct_distance_m - 1e-9 ||
                       std::abs(other.pose.z() - peak.pose.z()) > CoarseConfig{}.distinct_angle_rad - 1e-9;
    EXPECT_TRUE(apart) << other.pose.transpose();
    EXPECT_LE(other.score, peak.score);
  }
}

TEST(relocalization_coarse, EmptyInputsFindNothing) {
  Scene scene = sceneAt(50.0, 0.0);
  CoarseMatcher matcher{CoarseConfig{}};
  const CoarseWindow window{Eigen::Vector3d(50.0, 24.0, 0.0), Eigen::Vector3d(2.0, 2.0, 0.1)};
  EXPECT_FALSE(matcher.search({}, window, scene.set).found);
  TileSet empty;
  EXPECT_FALSE(matcher.search(scene.level_xy, window, empty).found);
  EXPECT_EQ(CoarseMatcher::scoreAt(scene.level_xy, Eigen::Vector3d(50.0, 24.0, 0.0), empty), 0.0);
}

}  // namespace
}  // namespace rivermap::relocalization
