// Ray caster: ranges against hand-built boxes computed by hand, BVH against brute force, misses, pass masks.
#include "shared/sim/ray_caster.hpp"

#include <gtest/gtest.h>

#include <random>

#include "shared/sim/scenario.hpp"
#include "shared/sim/world_builder.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

using test::makeBox;

TEST(sim_ray_caster, AxisAlignedWallAtKnownDistance) {
  // Wall face at x = 10 (box from x = 10 to 10.6).
  const RayCaster caster({makeBox({10.3, 0.0, 0.0}, {0.3, 5.0, 3.0})}, 0);
  RayHit hit;
  ASSERT_TRUE(caster.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 200.0, hit));
  EXPECT_NEAR(hit.range_m, 10.0, 1e-12);
  EXPECT_EQ(hit.box, 0);
  EXPECT_NEAR((hit.normal - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);
  // Oblique ray at 20 degrees in the horizontal plane: 10 / cos(20) (meets the face at y = 3.6 < 5).
  const Eigen::Vector3d d(std::cos(20 * test::kDeg), std::sin(20 * test::kDeg), 0.0);
  ASSERT_TRUE(caster.cast(Eigen::Vector3d::Zero(), d, 200.0, hit));
  EXPECT_NEAR(hit.range_m, 10.0 / std::cos(20 * test::kDeg), 1e-12);
  // At 30 degrees it passes the wall's end (y = 5.8 > 5).
  const Eigen::Vector3d past(std::cos(30 * test::kDeg), std::sin(30 * test::kDeg), 0.0);
  EXPECT_FALSE(caster.cast(Eigen::Vector3d::Zero(), past, 200.0, hit));
  // From behind the wall (x = 20 looking back): the far face at x = 10.6.
  ASSERT_TRUE(caster.cast(Eigen::Vector3d(20, 0, 0), -Eigen::Vector3d::UnitX(), 200.0, hit));
  EXPECT_NEAR(hit.range_m, 9.4, 1e-12);
  EXPECT_NEAR((hit.normal - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
  // Straight up into the underside of a deck.
  const RayCaster deck({makeBox({0, 0, 6.0}, {5, 5, 1.0})}, 0);
  ASSERT_TRUE(deck.cast(Eigen::Vector3d(1, 2, 2.4), Eigen::Vector3d::UnitZ(), 40.0, hit));
  EXPECT_NEAR(hit.range_m, 2.6, 1e-12);
  EXPECT_NEAR(hit.normal.z(), -1.0, 1e-12);
}

TEST(sim_ray_caster, YawedBoxHitAtComputedDistance) {
  const double yaw = 30 * test::kDeg;
  const Eigen::Vector3d center(20, 5, 1), half(2, 1, 2);
  const RayCaster caster({makeBox(center, half, yaw)}, 0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // A point on the box's local -x face, reached from the origin (which lies on that face's outer side).
  const Eigen::Vector3d on_face = center + R * Eigen::Vector3d(-half.x(), 0.5, 0.3);
  const Eigen::Vector3d direction = on_face.normalized();
  RayHit hit;
  ASSERT_TRUE(caster.cast(Eigen::Vector3d::Zero(), direction, 200.0, hit));
  EXPECT_NEAR(hit.range_m, on_face.norm(), 1e-9);
  const Eigen::Vector3d expected_normal = R * Eigen::Vector3d(-1, 0, 0);
  EXPECT_NEAR((hit.normal - expected_normal).norm(), 0.0, 1e-12);
  EXPECT_LT(hit.normal.dot(direction), 0.0) << "the normal faces the ray";
  EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-12);
  // Along the box's local y axis, 7 m from the +y face: range 7, normal +y of the box.
  const Eigen::Vector3d from = center + R * Eigen::Vector3d(0.4, half.y() + 7.0, -0.5);
  ASSERT_TRUE(caster.cast(from, R * Eigen::Vector3d(0, -1, 0), 200.0, hit));
  EXPECT_NEAR(hit.range_m, 7.0, 1e-9);
  EXPECT_NEAR((hit.normal - R * Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
}

TEST(sim_ray_caster, MissesReturnFalse) {
  const RayCaster caster({makeBox({10.3, 0.0, 0.0}, {0.3, 5.0, 3.0})}, 0);
  RayHit hit;
  EXPECT_FALSE(caster.cast(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(), 200.0, hit));  // away from it
  EXPECT_FALSE(caster.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 9.99, hit));    // too short
  EXPECT_FALSE(caster.cast(Eigen::Vector3d(0, 0, 3.5), Eigen::Vector3d::UnitX(), 200.0, hit));  // over its top
  EXPECT_FALSE(caster.cast(Eigen::Vector3d(0, 5.2, 0), Eigen::Vector3d::UnitX(), 200.0, hit));  // past its end
  EXPECT_FALSE(caster.cast(Eigen::Vector3d(10.3, 0, 0), Eigen::Vector3d::UnitX(), 200.0, hit));  // from inside
  EXPECT_FALSE(caster.castBruteForce(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(), 200.0, hit));
  const RayCaster empty({}, 0);
  EXPECT_FALSE(empty.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 200.0, hit));
  EXPECT_FALSE(empty.castBruteForce(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 200.0, hit));
}

TEST(sim_ray_caster, PassMaskHidesBoxesOfOtherPasses) {
  const std::vector<Box> boxes = {
      makeBox({10.3, 0, 0}, {0.3, 5, 3}, 0.0, SurfaceClass::kMooredBoat, PassMask{1} << 1),  // pass 1 only
      makeBox({30.3, 0, 0}, {0.3, 5, 3}, 0.0, SurfaceClass::kWall, kAllPasses)};
  const RayCaster pass0(boxes, 0), pass1(boxes, 1);
  EXPECT_EQ(pass0.boxes().size(), 1u);
  EXPECT_EQ(pass1.boxes().size(), 2u);
  RayHit hit;
  ASSERT_TRUE(pass0.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 200.0, hit));
  EXPECT_NEAR(hit.range_m, 30.0, 1e-12) << "the pass-1 boat must be invisible to pass 0";
  EXPECT_EQ(pass0.boxes()[static_cast<size_t>(hit.box)].surface, SurfaceClass::kWall);
  ASSERT_TRUE(pass1.cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 200.0, hit));
  EXPECT_NEAR(hit.range_m, 10.0, 1e-12);
  EXPECT_EQ(pass1.boxes()[static_cast<size_t>(hit.box)].surface, SurfaceClass::kMooredBoat);
}

TEST(sim_ray_caster, BvhAgreesWithBruteForceInTinyWorld) {
  const ScenarioConfig scenario = loadScenario("tiny");
  const World world = buildWorld(scenario);
  for (int pass = 0; pass < 2; ++pass) {
    const RayCaster caster(world.boxes, pass);
    ASSERT_GT(caster.boxes().size(), 100u);
    EXPECT_GT(caster.nodeCount(), 1u);
    const Reach& main = world.reach("main");
    std::mt19937_64 rng(1234 + pass);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1.0);
    int hits = 0, same_box = 0, ties = 0;
    constexpr int kRays = 25000;
    for (int i = 0; i < kRays; ++i) {
      // Half the origins on the river (as the sensors see it), half anywhere in and above the world.
      Eigen::Vector3d origin;
      if (i % 2 == 0) {
        const double s = unit(rng) * main.centerline.length_m();
        const Eigen::Vector2d xy = main.centerline.pointAt(s) + (unit(rng) - 0.5) * 0.8 * main.widthAt(s) * main.centerline.normalAt(s);
        origin = Eigen::Vector3d(xy.x(), xy.y(), 0.5 + 2.5 * unit(rng));
      } else {
        origin = Eigen::Vector3d(-30 + 440 * unit(rng), -60 + 170 * unit(rng), -1 + 20 * unit(rng));
      }
      const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      RayHit a, b;
      const bool hit_a = caster.cast(origin, direction, 200.0, a);
      const bool hit_b = caster.castBruteForce(origin, direction, 200.0, b);
      ASSERT_EQ(hit_a, hit_b) << "ray " << i;
      if (!hit_a) continue;
      ++hits;
      ASSERT_NEAR(a.range_m, b.range_m, 1e-9) << "ray " << i;
      if (a.box == b.box) {
        ++same_box;
        EXPECT_NEAR((a.normal - b.normal).norm(), 0.0, 1e-12);
      } else {
        // Two boxes at the same range (overlapping wall segments, stair steps sharing a face): either is
        // right, but the hit point must then lie on the surface of both.
        ++ties;
        const Eigen::Vector3d p = origin + a.range_m * direction;
        EXPECT_LT(distanceToBoxSurface_m(caster.boxes()[static_cast<size_t>(a.box)], p), 1e-7) << "ray " << i;
        EXPECT_LT(distanceToBoxSurface_m(caster.boxes()[static_cast<size_t>(b.box)], p), 1e-7) << "ray " << i;
      }
      EXPECT_LE(a.range_m, 200.0);
      EXPECT_GT(a.range_m, 0.0);
    }
    EXPECT_GT(hits, kRays / 4) << "too few hits for a meaningful comparison";
    EXPECT_LE(ties, hits / 100);
    std::printf("pass %d: %d rays, %d hits, %d same box, %d ties\n", pass, kRays, hits, same_box, ties);
  }
}

}  // namespace
}  // namespace rivermap::sim
