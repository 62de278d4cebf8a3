// Scenario parsing: the named scenarios load, and every kind of mistake is an InputError naming the field.
#include "shared/sim/scenario.hpp"

#include <gtest/gtest.h>

#include "shared/sim/world_builder.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

using test::errorOf;

// A minimal valid scenario with a placeholder for mistakes.
std::string scenarioWith(const std::string& pass_extra, const std::string& root_extra = "",
                         const std::string& reach = R"({"name": "main", "control_points_m": [[0, 0], [100, 0]]})",
                         const std::string& leg_reach = "main") {
  return R"({"name": "t", )" + root_extra + R"("world": {"reaches": [)" + reach + R"(]},
    "passes": [{"name": "survey", "start_utc": "2023-05-12T03:00:00Z", )" + pass_extra +
         R"("route": [{"reach": ")" + leg_reach + R"(", "from_s_m": 1, "to_s_m": 90}]}],
    "lidars": [{"name": "vlp32c", "model": "VLP-32C"}]})";
}

TEST(sim_scenario, NamedScenariosLoad) {
  const ScenarioConfig tiny = loadScenario("tiny");
  EXPECT_EQ(tiny.name, "tiny");
  EXPECT_EQ(tiny.seed, 7u);
  ASSERT_EQ(tiny.passes.size(), 2u);
  EXPECT_EQ(tiny.passes[1].name, "navigation");
  EXPECT_DOUBLE_EQ(tiny.passes[1].water_level_m, 0.3);
  ASSERT_EQ(tiny.lidars.size(), 2u);
  EXPECT_EQ(tiny.lidars[1].model, "VLP-16");
  EXPECT_DOUBLE_EQ(tiny.lidars[1].T_body_sensor.rpy_deg.y(), 45.0);
  EXPECT_DOUBLE_EQ(tiny.gnss.T_body_antenna.translation_m.z(), 2.4);
  EXPECT_DOUBLE_EQ(tiny.gnss.fix_sigma_horizontal_m, 0.021);  // default
  const ScenarioConfig demo = loadScenario("demo");
  EXPECT_EQ(demo.world.reaches.size(), 2u);
  EXPECT_EQ(demo.world.reaches[1].joins, "main");
  EXPECT_EQ(demo.world.bridges.size(), 5u);
  const ScenarioConfig starts = loadScenario("starts");
  ASSERT_EQ(starts.passes.size(), 4u);
  EXPECT_DOUBLE_EQ(starts.passes[0].start_speed_kn, 0.0);
  EXPECT_DOUBLE_EQ(starts.passes[0].rest_s, 5.0);
  EXPECT_DOUBLE_EQ(starts.passes[3].crab_deg[1], 5.0);
  const ScenarioConfig canal = loadScenario("canal");
  ASSERT_EQ(canal.world.expressways.size(), 1u);
  EXPECT_GE(canal.world.expressways[0].s_end_m - canal.world.expressways[0].s_begin_m, 800.0) << "a very long cover";
  ASSERT_EQ(canal.world.monotonous.size(), 1u);
  EXPECT_TRUE(canal.world.monotonous[0].bare);
  // The minimal text is valid (so the mistakes below are the only problem).
  EXPECT_NO_THROW(parseScenarioJson(scenarioWith(""), "t.json"));
}

TEST(sim_scenario, SceneAsMustNameAnEarlierPass) {
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("scene_as": "navigation", )"), "t.json"); }),
                  "passes[0].scene_as: 'navigation' is not an earlier pass");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("scene_as": "survey", )"), "t.json"); }),
                  "passes[0].scene_as: 'survey' is not an earlier pass");
}

TEST(sim_scenario, UnknownFieldIsNamed) {
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("sped_kn": [4, 5], )"), "t.json"); }), "sped_kn");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("colour": 1, )"), "t.json"); }), "colour");
  const std::string error = errorOf([] { parseScenarioJson(scenarioWith(R"("sped_kn": [4, 5], )"), "t.json"); });
  EXPECT_CONTAINS(error, "t.json");
  EXPECT_CONTAINS(error, "passes[0]");
}

TEST(sim_scenario, WrongTypeIsNamed) {
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("seed": "seven", )"), "t.json"); }), "seed");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("water_level_m": "high", )"), "t.json"); }),
                  "passes[0].water_level_m");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("speed_kn": [6, 4], )"), "t.json"); }), "speed_kn");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("stops": {"at_fraction": 0.5}, )"), "t.json"); }),
                  "stops");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson("{\"world\": [1, 2", "t.json"); }), "t.json");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("rest_s": 5, )"), "t.json"); }), "start_speed_kn 0");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("acceleration_mps2": 0, )"), "t.json"); }),
                  "passes[0].acceleration_mps2");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("crab_deg": [0, 40], )"), "t.json"); }), "crab_deg");
}

TEST(sim_scenario, MissingRequiredFieldsAreNamed) {
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(R"({"passes": []})", "t.json"); }), "world");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", "", R"({"control_points_m": [[0, 0], [100, 0]]})"), "t.json"); }),
                  "reaches[0].name");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", "", R"({"name": "main"})"), "t.json"); }),
                  "control_points_m");
  std::string no_pass_name = scenarioWith("");
  no_pass_name.replace(no_pass_name.find(R"("name": "survey", )"), std::string(R"("name": "survey", )").size(), "");
  EXPECT_CONTAINS(errorOf([&] { parseScenarioJson(no_pass_name, "t.json"); }), "passes[0].name");
  std::string no_lidar_model = scenarioWith("");
  no_lidar_model.replace(no_lidar_model.find(R"(, "model": "VLP-32C")"), std::string(R"(, "model": "VLP-32C")").size(), "");
  EXPECT_CONTAINS(errorOf([&] { parseScenarioJson(no_lidar_model, "t.json"); }), "lidars[0].model");
  std::string no_route = scenarioWith("");
  no_route.replace(no_route.find(R"("route")"), std::string(R"("route")").size(), R"("ignored_route")");
  EXPECT_CONTAINS(errorOf([&] { parseScenarioJson(no_route, "t.json"); }), "ignored_route");
}

TEST(sim_scenario, UnknownReachInARouteIsNamed) {
  const std::string error = errorOf([] { parseScenarioJson(scenarioWith("", "", R"({"name": "main", "control_points_m": [[0, 0], [100, 0]]})", "canal"), "t.json"); });
  EXPECT_CONTAINS(error, "canal");
  EXPECT_CONTAINS(error, "route");
  EXPECT_CONTAINS(error, "survey");
}

// Profiles set the defaults; the scenario's own fields override them; --profile (the override) replaces the file's.
TEST(sim_scenario, AProfileSetsTheDefaultsAndTheScenarioOverridesThem) {
  const ScenarioConfig easy = parseScenarioJson(scenarioWith(""), "t.json");
  EXPECT_EQ(easy.profile, "easy");
  EXPECT_EQ(easy.gnss.multipath_sigma_fix_m, 0.0);
  EXPECT_EQ(easy.passes[0].wave_roll_deg, 0.0);
  EXPECT_EQ(easy.lidars[0].mounting_error_deg, 0.0);
  const ScenarioConfig river = parseScenarioJson(scenarioWith("", R"("profile": "river", )"), "t.json");
  EXPECT_GT(river.gnss.multipath_sigma_fix_m, 0.0);
  EXPECT_GT(river.passes[0].wave_roll_deg, 0.0);
  EXPECT_GT(river.passes[0].water_wave_height_m, 0.0);
  EXPECT_GT(river.lidars[0].mounting_error_deg, 0.0);
  EXPECT_TRUE(river.lidars[0].water_grazing_falloff);
  const ScenarioConfig own = parseScenarioJson(
      scenarioWith(R"("wave_roll_deg": 0, )", R"("profile": "river", "gnss": {"time_offset_s": 0.02}, )"), "t.json");
  EXPECT_EQ(own.passes[0].wave_roll_deg, 0.0);
  EXPECT_EQ(own.gnss.time_offset_s, 0.02);
  EXPECT_GT(own.gnss.float_bias_sigma_m, 0.0) << "the profile's other defaults stay";
  EXPECT_EQ(parseScenarioJson(scenarioWith(""), "t.json", "river").profile, "river");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("profile": "hard", )"), "t.json"); }),
                  "t.json.profile: unknown profile 'hard'");
}

TEST(sim_scenario, TheWorldSeedIsSeparateFromTheSamplingSeed) {
  const ScenarioConfig plain = parseScenarioJson(scenarioWith("", R"("seed": 4, )"), "t.json");
  EXPECT_EQ(plain.worldSeed(), 4u) << "without world_seed the world follows the seed";
  const ScenarioConfig own = parseScenarioJson(scenarioWith("", R"("seed": 4, "world_seed": 9, )"), "t.json");
  EXPECT_EQ(own.seed, 4u);
  EXPECT_EQ(own.worldSeed(), 9u);
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("world_seed": -2, )"), "t.json"); }), "world_seed");
  // Another world seed: the same reaches, other buildings and boats.
  const ScenarioConfig tiny = loadScenario("tiny");
  ScenarioConfig other = tiny;
  other.world_seed = 12345;
  const World a = buildWorld(tiny), b = buildWorld(other);
  ASSERT_EQ(a.reaches.size(), b.reaches.size());
  EXPECT_NEAR(a.reaches[0].centerline.length_m(), b.reaches[0].centerline.length_m(), 1e-9);
  size_t same = 0;
  for (size_t i = 0; i < std::min(a.boxes.size(), b.boxes.size()); ++i)
    same += a.boxes[i].center_m.isApprox(b.boxes[i].center_m, 1e-9) ? 1 : 0;
  EXPECT_LT(static_cast<double>(same), 0.5 * static_cast<double>(a.boxes.size())) << "the features moved";
}

TEST(sim_scenario, BadBehaviourValuesAreNamed) {
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("gnss": {"multipath_sigma_fix_m": -1}, )"), "t.json"); }),
                  "t.json.gnss.multipath_sigma_fix_m: must not be negative");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("gnss": {"wrong_refix_probability": 2}, )"), "t.json"); }),
                  "wrong_refix_probability");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith("", R"("gnss": {"time_offset_s": 5}, )"), "t.json"); }),
                  "time_offset_s");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("wave_roll_deg": 40, )"), "t.json"); }), "wave_roll_deg");
  EXPECT_CONTAINS(errorOf([] { parseScenarioJson(scenarioWith(R"("water_wave_height_m": 5, )"), "t.json"); }),
                  "water_wave_height_m");
}

TEST(sim_scenario, MissingScenarioIsAnInputError) {
  const std::string error = errorOf([] { loadScenario("nonexistent"); });
  EXPECT_CONTAINS(error, "nonexistent");
  EXPECT_EQ(error.find("(no InputError)"), std::string::npos);
  EXPECT_EQ(error.find("(not an InputError)"), std::string::npos);
  EXPECT_CONTAINS(errorOf([] { loadScenario("/no/such/dir/scenario.json"); }), "/no/such/dir/scenario.json");
}

}  // namespace
}  // namespace rivermap::sim
