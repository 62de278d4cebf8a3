#pragma once
// The first seconds of passes of a scenario (above all the starts scenario, shared/sim/scenarios/starts.json:
// a boat leaving its pontoon, one already at 8 m/s along a bare bank, ...), generated into `root` with its
// world.json, for tests of how the positioning starts.
#include <filesystem>
#include <string>

#include "shared/dataset/pass_dataset.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap::test {

/// The first `seconds` of a pass of a named scenario, with the scenario's world.json beside it.
inline dataset::PassDataset generateScenarioPass(const std::filesystem::path& root, const std::string& scenario_name,
                                                 const std::string& pass_name, double seconds,
                                                 sim::LidarFormat format = sim::LidarFormat::kPcd,
                                                 const std::string& profile = {}) {
  std::filesystem::create_directories(root);
  const sim::ScenarioConfig scenario = sim::loadScenario(scenario_name, profile);
  const sim::World world = sim::buildWorld(scenario);
  std::vector<std::string> names;
  std::size_t index = scenario.passes.size();
  for (std::size_t i = 0; i < scenario.passes.size(); ++i) {
    names.push_back(scenario.passes[i].name);
    if (scenario.passes[i].name == pass_name) index = i;
  }
  if (!std::filesystem::exists(root / "world.json")) sim::writeWorldJson(root / "world.json", world, names);
  sim::GenerateOptions options;
  options.max_duration_s = seconds;
  options.lidar_format = format;
  return dataset::PassDataset::open(sim::generatePass(scenario, world, index, root, options).folder);
}

inline dataset::PassDataset generateStartsPass(const std::filesystem::path& root, const std::string& pass_name,
                                               double seconds) {
  return generateScenarioPass(root, "starts", pass_name, seconds);
}

}  // namespace rivermap::test
