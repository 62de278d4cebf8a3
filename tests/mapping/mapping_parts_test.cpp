// The parts of the map builder on synthetic input whose answer is known by construction: deskewing, voxel
// means, occupancy (a box that leaves, a wall that stays), the box index against brute force, pass specs.
#include <gtest/gtest.h>

#include <random>

#include "server/mapping/box_index.hpp"
#include "server/mapping/map_build_config.hpp"
#include "server/mapping/occupancy_tiles.hpp"
#include "server/mapping/section_lookup.hpp"
#include "server/mapping/survey_pass.hpp"
#include "server/mapping/sweep_projector.hpp"
#include "server/mapping/voxel_centroids.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::mapping {
namespace {

using test::errorOf;

TEST(mapping_sweep_projector, EachReturnMovesWithThePoseAtItsFiringTime) {
  // The LiDAR moves 1 m along x and turns 90 deg about z over the 0.1 s sweep.
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity(), end = Eigen::Isometry3d::Identity();
  start.translation() = Eigen::Vector3d(10.0, 0.0, 2.0);
  end.translation() = Eigen::Vector3d(11.0, 0.0, 2.0);
  end.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  io::LidarCloud cloud = {{5.0f, 0.0f, 0.0f, 0.0f, 0, 0.0f},
                          {5.0f, 0.0f, 0.0f, 0.0f, 0, 0.05f},
                          {5.0f, 0.0f, 0.0f, 0.0f, 0, 0.1f},
                          {0.0f, 0.0f, 0.0f, 0.0f, 0, 0.02f},                 // zero range
                          {std::nanf(""), 1.0f, 1.0f, 0.0f, 0, 0.02f},        // NaN
                          {1.0f, 0.0f, 0.0f, 0.0f, 0, 0.02f},                 // closer than min range
                          {500.0f, 0.0f, 0.0f, 0.0f, 0, 0.02f}};              // beyond max range
  SweepProjector projector(2.0, 100.0);
  ProjectedSweep out;
  projector.project(cloud, start, end, 0.1, out);
  ASSERT_EQ(out.points_map.size(), 3u);
  EXPECT_LT((out.points_map[0] - Eigen::Vector3d(15.0, 0.0, 2.0)).norm(), 1e-9);
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);  // half way: 45 deg, 0.5 m
  EXPECT_LT((out.points_map[1] - Eigen::Vector3d(10.5 + 5 * c, 5 * s, 2.0)).norm(), 1e-3);
  EXPECT_LT((out.points_map[2] - Eigen::Vector3d(11.0, 5.0, 2.0)).norm(), 1e-6);
  EXPECT_LT((out.origins_map[1] - Eigen::Vector3d(10.5, 0.0, 2.0)).norm(), 1e-6);  // t is float
  EXPECT_FLOAT_EQ(out.range_m[2], 5.0f);
}

TEST(mapping_voxel_centroids, NeighbourhoodMeanRemovesTheBiasOfVoxelFaces) {
  // A wall at x = 1.03 (3 cm into a 0.1 m voxel) with 3 cm of noise across it: many returns land in the voxel
  // in front, whose plain centroid sits off the wall; the neighbourhood mean does not.
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::uniform_real_distribution<double> along(0.0, 2.0);
  VoxelCentroids plain(0.1), smooth(0.1);
  for (int i = 0; i < 200000; ++i) {
    const Eigen::Vector3d p(1.03 + noise(rng), along(rng), 1.5 + 0.5 * along(rng));
    plain.add(p);
    smooth.add(p);
  }
  const auto worst = [](const std::vector<VoxelCentroid>& points) {
    std::vector<double> d;
    for (const auto& v : points) d.push_back(std::abs(v.centroid_m.x() - 1.03));
    std::sort(d.begin(), d.end());
    return d[d.size() / 2];
  };
  const auto plain_points = plain.centroids(2, 0.0), smooth_points = smooth.centroids(2, 0.15);
  EXPECT_GT(worst(plain_points), 0.02);   // measured: 0.035 m
  EXPECT_LT(worst(smooth_points), 0.003);  // measured: 0.001 m
  // One point per voxel, sorted by (iy, ix, iz), each inside its voxel.
  for (std::size_t i = 0; i < smooth_points.size(); ++i) {
    const auto& v = smooth_points[i];
    EXPECT_EQ(v.ix, static_cast<int>(std::floor(v.centroid_m.x() / 0.1)));
    if (i == 0) continue;
    const auto& u = smooth_points[i - 1];
    EXPECT_TRUE(std::tie(u.iy, u.ix, u.iz) < std::tie(v.iy, v.ix, v.iz));
  }
  // Spikes (one return in a voxel) are dropped by min_points.
  VoxelCentroids spikes(0.1);
  spikes.add(Eigen::Vector3d(5.0, 5.0, 2.0));
  spikes.add(Eigen::Vector3d(5.01, 5.01, 2.01));
  spikes.add(Eigen::Vector3d(7.0, 5.0, 2.0));
  EXPECT_EQ(spikes.centroids(2, 0.15).size(), 1u);
  EXPECT_EQ(spikes.sparseCount(2), 1u);
  EXPECT_CONTAINS(errorOf([&] { spikes.add(Eigen::Vector3d(2e5, 0.0, 0.0)); }), "beyond the voxel grid");
}

/// Rays from a boat driving along y = 0 at z = 2 to the wall x = 10 and (first pass only) to a box in front of it.
void scan(OccupancyTiles& tiles, bool box_present, double y_begin, int sweeps) {
  std::vector<Eigen::Vector3d> origins, ends;
  for (int k = 0; k < sweeps; ++k) {
    origins.clear(), ends.clear();
    const Eigen::Vector3d o(0.0, y_begin + 0.5 * k, 2.0);
    for (double dy = -20.0; dy <= 20.0; dy += 0.1) {
      for (double dz = -0.4; dz <= 0.4; dz += 0.1) {
        const Eigen::Vector3d wall(10.0, o.y() + dy, 2.0 + dz);
        Eigen::Vector3d end = wall;
        // The box: 6 <= x, |y - 20| <= 1.5; a ray towards the wall stops at its face x = 6.
        const double t = 6.0 / 10.0;
        const Eigen::Vector3d at_face = o + t * (wall - o);
        if (box_present && std::abs(at_face.y() - 20.0) <= 1.5) end = at_face;
        origins.push_back(o);
        ends.push_back(end);
      }
    }
    tiles.insertSweep(origins, ends);
  }
}

TEST(mapping_occupancy, ABoxSeenFreeLaterGoesTheWallStays) {
  OccupancyTiles tiles(0.2, 50.0, 0.4, 0.03);
  scan(tiles, true, 0.0, 80);   // survey: the box at y = 20 is there
  scan(tiles, false, 0.0, 80);  // a later pass: it is gone
  tiles.finish();
  EXPECT_TRUE(tiles.seenFree(Eigen::Vector3d(6.02, 20.0, 2.0), 0.3));   // the box's face
  EXPECT_TRUE(tiles.seenFree(Eigen::Vector3d(6.02, 19.0, 1.8), 0.3));
  EXPECT_FALSE(tiles.seenFree(Eigen::Vector3d(10.02, 20.0, 2.0), 0.3));  // the wall behind it
  EXPECT_FALSE(tiles.seenFree(Eigen::Vector3d(10.02, 5.0, 2.1), 0.3));
  EXPECT_FALSE(tiles.seenFree(Eigen::Vector3d(30.0, 5.0, 2.0), 0.3));    // never observed
  EXPECT_FALSE(tiles.occupancy(Eigen::Vector3d(30.0, 5.0, 2.0)).has_value());
  EXPECT_LT(*tiles.occupancy(Eigen::Vector3d(3.0, 5.0, 2.0)), 0.2);      // free water in front
  EXPECT_GT(*tiles.occupancy(Eigen::Vector3d(10.02, 5.0, 2.0)), 0.9);
  // The trees are split at tile edges (x = 0 and y = 0, 50): the boat at x = 0 looks into two columns of tiles.
  const std::string bt = tiles.binaryTile({0, 0});
  EXPECT_EQ(bt.rfind("# Octomap OcTree binary file", 0), 0u);
  EXPECT_NE(bt.find("res 0.2"), std::string::npos);
  EXPECT_THROW(tiles.occupancy(Eigen::Vector3d(3.0, 5.0, 2.0)), std::logic_error);
}

TEST(mapping_occupancy, AnObjectThatAppearsLaterStays) {
  OccupancyTiles tiles(0.2, 50.0, 0.4, 0.03);
  scan(tiles, false, 0.0, 80);  // free first
  scan(tiles, true, 0.0, 80);   // then the box is there
  tiles.finish();
  EXPECT_FALSE(tiles.seenFree(Eigen::Vector3d(6.02, 20.0, 2.0), 0.3));
}

TEST(mapping_box_index, AgreesWithBruteForce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<sim::Box> boxes;
  for (int i = 0; i < 300; ++i) {
    sim::Box b;
    b.center_m = Eigen::Vector3d(200 * u(rng), 100 * u(rng), 3 * u(rng));
    b.half_extents_m = Eigen::Vector3d(0.2 + 8 * u(rng), 0.2 + 2 * u(rng), 0.2 + 3 * u(rng));
    b.yaw_rad = 6.28 * u(rng);
    boxes.push_back(b);
  }
  const BoxIndex index(boxes, 2.0);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(-10 + 220 * u(rng), -10 + 120 * u(rng), 4 * u(rng));
    double brute = 5.0;
    for (const auto& b : boxes) brute = std::min(brute, sim::distanceToBoxSurface_m(b, p));
    ASSERT_NEAR(index.distance_m(p, 5.0), brute, 1e-12) << p.transpose();
  }
  EXPECT_EQ(BoxIndex({}).distance_m(Eigen::Vector3d::Zero(), 5.0), 5.0);
}

TEST(mapping_section_lookup, LabelOfTheNearestPose) {
  Trajectory poses;
  for (int i = 0; i < 100; ++i) {
    StampedPose p;
    p.stamp_s = 100.0 + i;
    p.T_map_frame.translation() = Eigen::Vector3d(2.0 * i, 0.0, 0.0);
    poses.push_back(p);
  }
  const std::vector<SectionLabel> labels = {{100.0, CoverKind::kOpenSky, false}, {150.0, CoverKind::kLongCover, true}};
  SectionLookup lookup;
  lookup.add(poses, labels);
  EXPECT_EQ(lookup.labelNear({20.0, 15.0}, 100.0)->cover, CoverKind::kOpenSky);
  EXPECT_EQ(lookup.labelNear({120.0, -30.0}, 100.0)->cover, CoverKind::kLongCover);
  EXPECT_TRUE(lookup.labelNear({120.0, -30.0}, 100.0)->monotonous_wall);
  EXPECT_FALSE(lookup.labelNear({500.0, 0.0}, 100.0).has_value());
}

TEST(mapping_config, PassSpecsAndSettingsAreChecked) {
  EXPECT_EQ(parsePassSpec("out/demo/survey:adjusted.tum", "").trajectory, "adjusted.tum");
  EXPECT_EQ(parsePassSpec("a:b/c:d.tum", "").folder, "a:b/c");  // the last ':' splits
  EXPECT_EQ(parsePassSpec("out/demo/survey", "ground-truth").trajectory, "ground-truth");
  EXPECT_CONTAINS(errorOf([] { parsePassSpec("out/demo/survey", ""); }), "no trajectory; give DIR:TRAJ.tum");
  EXPECT_CONTAINS(errorOf([] { parsePassSpec(":x.tum", ""); }), "no pass folder");
  MapBuildConfig c;
  EXPECT_NO_THROW(validate(c));
  c.tile_size_m = 25.5;
  EXPECT_CONTAINS(errorOf([&] { validate(c); }), "tile size");
  c = {};
  c.transient.resolution_m = 0.3;  // 50 m is no whole multiple of 0.3 m
  EXPECT_CONTAINS(errorOf([&] { validate(c); }), "octree resolution");
  c = {};
  c.band_min_m = 2.5;
  c.band_max_m = 1.5;
  EXPECT_CONTAINS(errorOf([&] { validate(c); }), "band");
}

}  // namespace
}  // namespace rivermap::mapping
