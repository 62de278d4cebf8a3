// MapTile and TileSet: nearest points and coarse likelihoods across tile borders against brute force over
// all points, the pyramid's windows against their cells, and tiles built with other layouts refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/tile_set.hpp"

namespace rivermap::relocalization {
namespace {

constexpr double kTile = 10.0;  // small tiles: most queries land near a border

map_store::MapTileGeometry geometry() {
  map_store::MapTileGeometry g;
  g.tile_size_m = kTile;
  g.band_min_z_m = 0.0;
  g.band_max_z_m = 2.0;
  return g;
}

// Two walls across the tile borders around the corner (10, 10) on a 0.1 m grid (one point per cell of the
// index's planar spacing, so it keeps them all) and loose clutter (no plane: kept as it is); four tiles.
std::vector<Eigen::Vector3f> cornerPoints(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 20.0), h(0.0, 2.0);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 200; ++i)
    for (int k = 0; k < 20; ++k) {
      const double a = (i + 0.5) * 0.1, z = (k + 0.5) * 0.1;
      points.emplace_back(a, 9.75, z);   // wall across the x border
      points.emplace_back(10.25, a, z);  // wall across the y border
    }
  while (points.size() < 9500) {  // clutter, away from the walls (near one it could look planar and be thinned)
    const Eigen::Vector3f p(static_cast<float>(u(rng)), static_cast<float>(u(rng)), static_cast<float>(h(rng)));
    if (std::abs(p.y() - 9.75f) > 0.6f && std::abs(p.x() - 10.25f) > 0.6f) points.push_back(p);
  }
  return points;
}

TileSet setOf(InMemoryTiles& tiles) {
  std::vector<std::shared_ptr<const map_store::MapTile>> list;
  tiles.tilesIn({-100, -100}, {100, 100}, list);
  TileSet set;
  set.assign(list);
  return set;
}

TEST(relocalization_tile_set, NearestAcrossBordersIsTheBruteForceNearest) {
  std::mt19937 rng(3);
  const auto points = cornerPoints(rng);
  auto tiles = InMemoryTiles::fromPoints(points, geometry(), map_store::MapTileConfig{});
  ASSERT_EQ(tiles.size(), 4u);
  const TileSet set = setOf(tiles);
  std::uniform_real_distribution<double> near_corner(8.0, 12.0), h(0.0, 2.0);
  int compared = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d q(near_corner(rng), near_corner(rng), h(rng));
    double best = 1e9;
    for (const auto& p : points) best = std::min(best, (p.cast<double>() - q).norm());
    registration::MapNeighbor neighbor;
    const bool found = set.nearest(q, neighbor);
    if (best > 0.5) continue;  // complete within half a 1 m voxel; beyond, the nearest of the 8 voxels
    ASSERT_TRUE(found) << "query " << q.transpose();
    EXPECT_NEAR(neighbor.distance_m, best, 1e-5) << "query " << q.transpose();
    ++compared;
  }
  EXPECT_GT(compared, 2000);
}

TEST(relocalization_tile_set, PlanarPointsCarryTheirWallsNormal) {
  std::mt19937 rng(4);
  auto tiles = InMemoryTiles::fromPoints(cornerPoints(rng), geometry(), map_store::MapTileConfig{});
  const TileSet set = setOf(tiles);
  registration::MapNeighbor neighbor;
  ASSERT_TRUE(set.nearest({3.0, 9.77, 1.0}, neighbor));  // on the wall y = 9.75, away from the other wall
  EXPECT_GT(std::abs(neighbor.normal.y()), 0.98);
  ASSERT_TRUE(set.nearest({10.27, 15.0, 1.0}, neighbor));
  EXPECT_GT(std::abs(neighbor.normal.x()), 0.98);
}

TEST(relocalization_tile_set, LikelihoodAcrossBordersIsTheMaximumOverAllPoints) {
  std::mt19937 rng(5);
  const auto points = cornerPoints(rng);
  const map_store::MapTileConfig config;
  auto tiles = InMemoryTiles::fromPoints(points, geometry(), config);
  const TileSet set = setOf(tiles);
  ASSERT_TRUE(set.hasGrid());
  const double r = set.gridResolution_m(), s = config.grid.sigma_m;
  const auto level0 = [&](std::int64_t cx, std::int64_t cy) {  // brute force at the cell centre
    const Eigen::Vector2d c((static_cast<double>(cx) + 0.5) * r, (static_cast<double>(cy) + 0.5) * r);
    double best = 1e9;
    for (const auto& p : points) best = std::min(best, (p.head<2>().cast<double>() - c).squaredNorm());
    return best > 9 * s * s ? 0.0 : 255.0 * std::exp(-best / (2 * s * s));
  };
  std::uniform_int_distribution<int> cell(static_cast<int>(8.0 / r), static_cast<int>(12.0 / r));
  for (int i = 0; i < 400; ++i) {
    const int cx = cell(rng), cy = cell(rng);
    EXPECT_NEAR(set.likelihood(0, cx, cy), level0(cx, cy), 1.0) << "cell " << cx << " " << cy;
  }
  // A level-h window is the maximum of its cells (windows straddling the borders included).
  for (const int level : {1, 3, 5}) {
    for (int i = 0; i < 40; ++i) {
      const int cx = cell(rng) - (1 << level) / 2, cy = cell(rng) - (1 << level) / 2;
      int expected = 0;
      for (int y = cy; y < cy + (1 << level); ++y)
        for (int x = cx; x < cx + (1 << level); ++x) expected = std::max<int>(expected, set.likelihood(0, x, y));
      EXPECT_EQ(set.likelihood(level, cx, cy), expected) << "level " << level << " cell " << cx << " " << cy;
    }
  }
}

TEST(relocalization_tile_set, TilesOfAnotherLayoutAreRefused) {
  std::mt19937 rng(6);
  const auto points = cornerPoints(rng);
  auto a = std::make_shared<const map_store::MapTile>(map::TileId{0, 0}, points, geometry(), map_store::MapTileConfig{});
  map_store::MapTileGeometry other = geometry();
  other.tile_size_m = 20.0;
  auto b = std::make_shared<const map_store::MapTile>(map::TileId{1, 0}, points, other, map_store::MapTileConfig{});
  TileSet set;
  EXPECT_THROW(set.assign({a, b}), std::invalid_argument);
  map_store::MapTileConfig coarser;
  coarser.grid.resolution_m = 0.8;
  auto c = std::make_shared<const map_store::MapTile>(map::TileId{1, 0}, points, geometry(), coarser);
  EXPECT_THROW(set.assign({a, c}), std::invalid_argument);
}

TEST(relocalization_tile_set, TileReportsItsSizeAndBuildTime) {
  std::mt19937 rng(7);
  const auto points = cornerPoints(rng);
  const map_store::MapTile tile(map::TileId{0, 0}, points, geometry(), map_store::MapTileConfig{});
  EXPECT_EQ(tile.inputPoints(), points.size());
  EXPECT_GT(tile.points().pointCount(), 0u);
  EXPECT_GT(tile.grid().bandPoints(), 0u);
  EXPECT_GT(tile.memoryBytes(), tile.points().memoryBytes());
  EXPECT_GE(tile.buildSeconds(), 0.0);
  EXPECT_EQ(tile.grid().cellsPerTileLog2(), 6);  // 10 m / 2^6 = 0.156 m, nearest 0.2 m of the powers of two
}

}  // namespace
}  // namespace rivermap::relocalization
