// The built worlds (tiny and demo): river widths measured wall to wall with rays, wall heights, monotonous
// banks free of features, bridges, the expressway, the junction, moored boats per pass, determinism, world.json.
#include "shared/sim/world.hpp"

#include <gtest/gtest.h>

#include "shared/sim/ray_caster.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"
#include "tests/support/test_support.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

struct Built {
  ScenarioConfig scenario;
  World world;
};

const Built& built(const std::string& name) {
  static std::map<std::string, Built> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    Built b;
    b.scenario = loadScenario(name);
    b.world = buildWorld(b.scenario);
    it = cache.emplace(name, std::move(b)).first;
  }
  return it->second;
}

double bottom(const Box& b) { return b.center_m.z() - b.half_extents_m.z(); }
double top(const Box& b) { return b.center_m.z() + b.half_extents_m.z(); }

TEST(sim_world, RiverWidthBetweenTheWallsIs15To40m) {
  for (const char* name : {"tiny", "demo"}) {
    const World& world = built(name).world;
    const RayCaster caster(world.boxes, 0);
    for (const auto& reach : world.reaches) {
      for (double w : reach.width_m) {
        EXPECT_GE(w, 15.0) << name << " " << reach.name;
        EXPECT_LE(w, 40.0) << name << " " << reach.name;
      }
      // Measured: from the centreline 1 m above the water, sideways to the walls on both sides.
      int measured = 0;
      double lo = 1e9, hi = 0;
      for (double s = 5.0; s < reach.centerline.length_m() - 5.0; s += 5.0) {
        const Eigen::Vector2d c = reach.centerline.pointAt(s), n = reach.centerline.normalAt(s);
        bool near_junction = false;  // across the junction the rays meet the other reach's far wall
        for (const auto& other : world.reaches) {
          if (&other == &reach) continue;
          double d = 0.0;
          const double so = other.centerline.project(c, &d);
          near_junction = near_junction || d - 0.5 * other.widthAt(so) < 40.0;
        }
        if (near_junction) continue;
        const Eigen::Vector3d origin(c.x(), c.y(), 1.0);
        RayHit left, right;
        if (!caster.cast(origin, Eigen::Vector3d(n.x(), n.y(), 0), 60.0, left) ||
            !caster.cast(origin, Eigen::Vector3d(-n.x(), -n.y(), 0), 60.0, right))
          continue;  // the junction has no wall on one side
        if (caster.boxes()[static_cast<size_t>(left.box)].surface != SurfaceClass::kWall ||
            caster.boxes()[static_cast<size_t>(right.box)].surface != SurfaceClass::kWall)
          continue;  // a boat, a pier or stairs in front of the wall
        const double width = left.range_m + right.range_m;
        lo = std::min(lo, width), hi = std::max(hi, width);
        ++measured;
        EXPECT_GE(width, 15.0 - 1.0) << name << " " << reach.name << " s=" << s << " (buttresses stand 0.45 m proud)";
        EXPECT_LE(width, 40.0 + 0.1) << name << " " << reach.name << " s=" << s;
      }
      std::printf("%s %s: %.0f m long, wall-to-wall %.1f-%.1f m over %d sections\n", name, reach.name.c_str(),
                  reach.centerline.length_m(), lo, hi, measured);
      EXPECT_GT(measured, static_cast<int>(reach.centerline.length_m() / 5.0 / 2.0));
    }
  }
}

TEST(sim_world, WallTopsAre3To4mAboveTheSurveyWater) {
  for (const char* name : {"tiny", "demo"}) {
    const Built& b = built(name);
    const double water = b.scenario.passes[0].water_level_m;
    size_t walls = 0;
    for (const auto& box : b.world.boxes) {
      if (box.surface != SurfaceClass::kWall) continue;
      ++walls;
      EXPECT_GE(top(box) - water, 3.0 - 1e-9) << name;
      EXPECT_LE(top(box) - water, 4.0 + 1e-9) << name;
      EXPECT_LT(bottom(box), water) << name << ": walls go down into the water";
    }
    EXPECT_GT(walls, 300u);
  }
}

bool isFeature(SurfaceClass s) {
  return s == SurfaceClass::kStairs || s == SurfaceClass::kLadder || s == SurfaceClass::kPipe ||
         s == SurfaceClass::kPier || s == SurfaceClass::kMooredBoat;
}

// Boxes standing at the banks of `reach` between s0 and s1 (centre within half the width + 6 m of the line).
std::vector<const Box*> bankBoxes(const World& world, const Reach& reach, double s0, double s1) {
  std::vector<const Box*> out;
  for (const auto& box : world.boxes) {
    double d = 0.0;
    const double s = reach.centerline.project(box.center_m.head<2>(), &d);
    if (s >= s0 && s <= s1 && d < 0.5 * reach.widthAt(s) + 6.0) out.push_back(&box);
  }
  return out;
}

TEST(sim_world, MonotonousBanksHaveNoFeatures) {
  for (const char* name : {"tiny", "demo"}) {
    const World& world = built(name).world;
    ASSERT_FALSE(world.monotonous_banks.empty()) << name;
    bool long_enough = false;
    for (const auto& span : world.monotonous_banks) {
      const Reach& reach = world.reach(span.reach);
      long_enough = long_enough || span.s_end_m - span.s_begin_m >= 80.0;
      size_t walls = 0;
      for (const Box* box : bankBoxes(world, reach, span.s_begin_m, span.s_end_m)) {
        EXPECT_FALSE(isFeature(box->surface)) << name << " " << span.reach << ": a " << toString(box->surface)
                                              << " within the monotonous span at " << box->center_m.transpose();
        if (box->surface == SurfaceClass::kWall) {
          ++walls;
          EXPECT_GT(box->half_extents_m.x(), 0.9) << name << ": a buttress (short wall box) within the monotonous span";
        }
      }
      EXPECT_GT(walls, static_cast<size_t>(span.s_end_m - span.s_begin_m) / 2) << "both banks have plain walls";
      // The check can fail: the 80 m before the span do have features.
      size_t features_before = 0;
      for (const Box* box : bankBoxes(world, reach, std::max(0.0, span.s_begin_m - 90.0), span.s_begin_m - 10.0))
        features_before += isFeature(box->surface) || (box->surface == SurfaceClass::kWall && box->half_extents_m.x() < 0.9);
      EXPECT_GT(features_before, 0u) << name << " " << span.name;
    }
    EXPECT_TRUE(long_enough) << name << ": a monotonous span of at least 80 m";
  }
}

TEST(sim_world, DemoBridgesExpresswayAndJunction) {
  const Built& b = built("demo");
  const World& world = b.world;
  const double water = b.scenario.passes[0].water_level_m;
  ASSERT_GE(world.bridges.size(), 4u);
  double widest = 0.0;
  for (const auto& span : world.bridges) {
    const Reach& reach = world.reach(span.reach);
    double deck_width = 0.0, underside = 1e9;
    for (const Box* box : bankBoxes(world, reach, span.s_begin_m - 1.0, span.s_end_m + 1.0)) {
      if (box->surface != SurfaceClass::kBridgeDeck) continue;
      deck_width = std::max(deck_width, 2.0 * box->half_extents_m.x());
      underside = std::min(underside, bottom(*box));
      // The deck spans the river: it reaches past both walls.
      EXPECT_GT(box->half_extents_m.y(), 0.5 * reach.widthAt(0.5 * (span.s_begin_m + span.s_end_m)));
    }
    ASSERT_GT(deck_width, 0.0) << span.name << " has no deck";
    EXPECT_GE(underside - water, 4.0 - 1e-9) << span.name;
    EXPECT_LE(underside - water, 6.0 + 1e-9) << span.name;
    EXPECT_NEAR(deck_width, span.s_end_m - span.s_begin_m, 1e-6) << span.name;
    widest = std::max(widest, deck_width);
  }
  EXPECT_GE(widest, 30.0);
  // Expressway: deck boxes covering >= 400 m of the reach without a gap.
  ASSERT_EQ(world.expressways.size(), 1u);
  const ReachSpan& xw = world.expressways[0];
  const Reach& main = world.reach(xw.reach);
  std::vector<std::pair<double, double>> cover;
  for (const auto& box : world.boxes) {
    if (box.surface != SurfaceClass::kExpresswayDeck || box.half_extents_m.x() < 3.0) continue;  // not pier caps
    const double s = main.centerline.project(box.center_m.head<2>());
    cover.emplace_back(s - box.half_extents_m.x(), s + box.half_extents_m.x());
  }
  std::sort(cover.begin(), cover.end());
  ASSERT_FALSE(cover.empty());
  double begin = cover[0].first, end = cover[0].second, longest = 0.0;
  for (const auto& [a, z] : cover) {
    if (a > end + 0.05) begin = a;
    end = std::max(end, z);
    longest = std::max(longest, end - begin);
  }
  EXPECT_GE(longest, 400.0);
  EXPECT_GE(xw.s_end_m - xw.s_begin_m, 400.0);
  // Junction: the branch starts on the main reach's centreline.
  const Reach& branch = world.reach("branch");
  double d = 1e9;
  main.centerline.project(branch.centerline.points().front(), &d);
  EXPECT_LT(d, 1e-6);
  EXPECT_LT(world.signedDistanceToWater_m(branch.centerline.pointAt(30.0)), -5.0);
}

TEST(sim_world, MooredBoatsDifferBetweenPasses) {
  for (const char* name : {"tiny", "demo"}) {
    const World& world = built(name).world;
    size_t both = 0, survey_only = 0, navigation_only = 0;
    for (const auto& box : world.boxes) {
      if (box.surface != SurfaceClass::kMooredBoat) {
        EXPECT_EQ(box.passes, kAllPasses) << name << ": only moored boats move between passes";
        continue;
      }
      const bool in0 = box.passes & 1u, in1 = box.passes & 2u;
      EXPECT_TRUE(in0 || in1);
      both += in0 && in1, survey_only += in0 && !in1, navigation_only += !in0 && in1;
    }
    std::printf("%s: moored boat boxes in both passes %zu, survey only %zu, navigation only %zu\n", name, both,
                survey_only, navigation_only);
    EXPECT_GT(both, 0u) << name;
    EXPECT_GT(survey_only, 0u) << name << ": removed or moved boats";
    if (std::string(name) == "demo") {
      EXPECT_GT(navigation_only, 0u) << name << ": moved boats";
    }
    EXPECT_NE(RayCaster(world.boxes, 0).boxes().size(), RayCaster(world.boxes, 1).boxes().size());
  }
}

TEST(sim_world, APassWithAnotherPassesSceneSeesItAndLeavesTheWorldAsItWas) {
  // The next day, nothing moved: a third pass seeing the navigation pass's scene (scene_as).
  for (const char* name : {"tiny", "demo"}) {
    const Built& base = built(name);
    ScenarioConfig next_day = base.scenario;
    PassConfig day2 = next_day.passes[1];
    day2.name = "navigation-day2";
    day2.scene_as = "navigation";
    day2.moored_boats_moved_fraction = day2.moored_boats_removed_fraction = 0.9;  // ignored: the scene is navigation's
    next_day.passes.push_back(day2);
    const World world = buildWorld(next_day);
    ASSERT_EQ(world.boxes.size(), base.world.boxes.size()) << name;
    std::size_t transient = 0;
    for (std::size_t i = 0; i < world.boxes.size(); ++i) {
      const Box& a = base.world.boxes[i];
      const Box& b = world.boxes[i];
      ASSERT_TRUE(a.center_m == b.center_m && a.half_extents_m == b.half_extents_m && a.yaw_rad == b.yaw_rad) << name << " box " << i;
      EXPECT_EQ(a.passes & 3u, b.passes & 3u) << name << " box " << i;
      EXPECT_EQ(b.passes >> 2 & 1u, b.passes >> 1 & 1u) << name << " box " << i << ": as in the navigation pass";
      transient += a.passes != kAllPasses;
    }
    EXPECT_GE(transient, 8u) << name << ": moored boats that come and go (tiny: 10 boxes)";
  }
}

TEST(sim_world, MooredBoatsMoveAndGoAwayAtTheConfiguredRates) {
  // Over many seeds of the demo world (moved 0.3, removed 0.2 in the navigation pass), boats counted by hull.
  ScenarioConfig scenario = loadScenario("demo");
  const PassConfig& nav = scenario.passes[1];
  double stay = 0, moved = 0, removed = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    scenario.seed = seed;
    const World world = buildWorld(scenario);
    for (const auto& b : world.boxes) {
      if (b.surface != SurfaceClass::kMooredBoat || b.half_extents_m.x() < 3.9) continue;  // hulls only
      const bool in0 = b.passes & 1u, in1 = b.passes & 2u;
      stay += in0 && in1, moved += !in0 && in1, removed += in0 && !in1;
    }
  }
  removed -= moved;  // a moved boat leaves a survey-only hull behind
  const double total = stay + moved + removed;
  ASSERT_GT(total, 200);
  std::printf("moored boats over 20 seeds: %.0f; stay %.3f, moved %.3f, removed %.3f\n", total, stay / total,
              moved / total, removed / total);
  EXPECT_NEAR(moved / total, nav.moored_boats_moved_fraction, 0.06);
  EXPECT_NEAR(removed / total, nav.moored_boats_removed_fraction, 0.06);
}

// The river profile's bank tops: trees (canopies over the wall tops), railings along them, people on some
// passes only; none on monotonous spans or bridges; the rest of the world where it was without them.
TEST(sim_world, BankTopsHoldTreesRailingsAndPeopleOutsideMonotonousSpans) {
  ScenarioConfig river = loadScenario("tiny", "river");
  const World with = buildWorld(river);
  river.world.tree_stretch_probability = river.world.railing_stretch_probability = river.world.people_per_km = 0.0;
  const World without = buildWorld(river);
  std::map<SurfaceClass, size_t> count;
  for (const auto& box : with.boxes) ++count[box.surface];
  std::printf("tiny, river profile: %zu canopies, %zu trunks, %zu railing boxes, %zu people\n", count[SurfaceClass::kFoliage],
              count[SurfaceClass::kTreeTrunk], count[SurfaceClass::kRailing], count[SurfaceClass::kPerson]);
  EXPECT_GT(count[SurfaceClass::kFoliage], 5u);
  EXPECT_EQ(count[SurfaceClass::kFoliage], count[SurfaceClass::kTreeTrunk]);
  EXPECT_GT(count[SurfaceClass::kRailing], 50u);
  EXPECT_GT(count[SurfaceClass::kPerson], 2u);
  // The other boxes are those of the world without bank tops, in the same order.
  std::vector<const Box*> others;
  for (const auto& box : with.boxes)
    if (box.surface != SurfaceClass::kFoliage && box.surface != SurfaceClass::kTreeTrunk &&
        box.surface != SurfaceClass::kRailing && box.surface != SurfaceClass::kPerson)
      others.push_back(&box);
  ASSERT_EQ(others.size(), without.boxes.size());
  for (size_t i = 0; i < others.size(); ++i) ASSERT_TRUE(others[i]->center_m == without.boxes[i].center_m) << i;
  const Reach& reach = with.reaches[0];
  const PassMask every_pass = (1u << river.passes.size()) - 1u;
  size_t away = 0;
  for (const auto& box : with.boxes) {
    const bool top_furniture = box.surface == SurfaceClass::kFoliage || box.surface == SurfaceClass::kRailing ||
                               box.surface == SurfaceClass::kPerson || box.surface == SurfaceClass::kTreeTrunk;
    if (!top_furniture) continue;
    const double s = reach.centerline.project(box.center_m.head<2>());
    for (const auto& span : with.monotonous_banks) EXPECT_FALSE(s > span.s_begin_m && s < span.s_end_m) << toString(box.surface);
    for (const auto& span : with.bridges) EXPECT_FALSE(s > span.s_begin_m - 2.0 && s < span.s_end_m + 2.0);
    EXPECT_GT(bottom(box), river.passes[0].water_level_m + 2.9) << "on the bank top, above the 3-4 m walls";
    if (box.surface == SurfaceClass::kPerson) {
      EXPECT_NE(box.passes & every_pass, 0u) << "there on some pass";
      away += (box.passes & every_pass) != every_pass ? 1 : 0;
    }
  }
  EXPECT_GT(away, 0u) << "people come and go: someone is missing from a pass";
}

TEST(sim_world, BuildingIsDeterministic) {
  const ScenarioConfig scenario = loadScenario("tiny");
  const World a = buildWorld(scenario), b = buildWorld(scenario);
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (size_t i = 0; i < a.boxes.size(); ++i) {
    EXPECT_EQ(a.boxes[i].center_m, b.boxes[i].center_m);
    EXPECT_EQ(a.boxes[i].half_extents_m, b.boxes[i].half_extents_m);
    EXPECT_EQ(a.boxes[i].yaw_rad, b.boxes[i].yaw_rad);
    EXPECT_EQ(a.boxes[i].surface, b.boxes[i].surface);
    EXPECT_EQ(a.boxes[i].passes, b.boxes[i].passes);
  }
  ScenarioConfig other = scenario;
  other.seed += 1;
  const World c = buildWorld(other);
  bool differs = c.boxes.size() != a.boxes.size();
  for (size_t i = 0; !differs && i < a.boxes.size(); ++i) differs = c.boxes[i].center_m != a.boxes[i].center_m;
  EXPECT_TRUE(differs) << "another seed should give another world";
}

using sim_world_json = ::rivermap::test::TempDirTest;

TEST_F(sim_world_json, RoundTripKeepsEveryBoxTo1e4) {
  const World& world = built("demo").world;
  writeWorldJson(path("world.json"), world, {"survey", "navigation"});
  std::vector<std::string> names;
  const World read = readWorldJson(path("world.json"), &names);
  EXPECT_EQ(names, (std::vector<std::string>{"survey", "navigation"}));
  ASSERT_EQ(read.boxes.size(), world.boxes.size());
  for (size_t i = 0; i < world.boxes.size(); ++i) {
    const Box &a = world.boxes[i], &b = read.boxes[i];
    ASSERT_LT((a.center_m - b.center_m).cwiseAbs().maxCoeff(), 1e-4) << "box " << i;
    ASSERT_LT((a.half_extents_m - b.half_extents_m).cwiseAbs().maxCoeff(), 1e-4) << "box " << i;
    ASSERT_NEAR(a.yaw_rad, b.yaw_rad, 1e-9);
    ASSERT_EQ(a.surface, b.surface);
    ASSERT_EQ(a.passes & 3u, b.passes) << "box " << i << ": masks keep the named passes";
    ASSERT_NEAR(a.reflectivity, b.reflectivity, 1e-6);
  }
  ASSERT_EQ(read.reaches.size(), world.reaches.size());
  for (size_t r = 0; r < world.reaches.size(); ++r) {
    EXPECT_EQ(read.reaches[r].name, world.reaches[r].name);
    ASSERT_EQ(read.reaches[r].centerline.points().size(), world.reaches[r].centerline.points().size());
    for (size_t i = 0; i < world.reaches[r].centerline.points().size(); ++i)
      ASSERT_LT((read.reaches[r].centerline.points()[i] - world.reaches[r].centerline.points()[i]).norm(), 1e-4);
    ASSERT_EQ(read.reaches[r].width_m.size(), world.reaches[r].width_m.size());
    for (size_t i = 0; i < world.reaches[r].width_m.size(); ++i)
      ASSERT_NEAR(read.reaches[r].width_m[i], world.reaches[r].width_m[i], 1e-4);
  }
  ASSERT_EQ(read.bridges.size(), world.bridges.size());
  for (size_t i = 0; i < world.bridges.size(); ++i) {
    EXPECT_EQ(read.bridges[i].name, world.bridges[i].name);
    EXPECT_NEAR(read.bridges[i].s_begin_m, world.bridges[i].s_begin_m, 1e-4);
    EXPECT_NEAR(read.bridges[i].s_end_m, world.bridges[i].s_end_m, 1e-4);
  }
  EXPECT_EQ(read.expressways.size(), world.expressways.size());
  EXPECT_EQ(read.monotonous_banks.size(), world.monotonous_banks.size());
  // A broken file names the problem.
  writeText("bad.json", R"({"format": "rivermap-world", "passes": ["a"], "reaches": [], "boxes": [{"class": "tree"}]})");
  EXPECT_CONTAINS(test::errorOf([&] { readWorldJson(path("bad.json")); }), "class");
  writeText("other.json", R"({"format": "something"})");
  EXPECT_CONTAINS(test::errorOf([&] { readWorldJson(path("other.json")); }), "format");
}

}  // namespace
}  // namespace rivermap::sim
