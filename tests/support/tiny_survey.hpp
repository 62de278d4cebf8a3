#pragma once
// The first seconds of the tiny scenario's survey pass, generated into `root` (with its world.json) for tests
// that need real sweeps and GNSS but not a whole pass.
#include <filesystem>

#include "shared/dataset/pass_dataset.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap::test {

inline dataset::PassDataset generateTinySurvey(const std::filesystem::path& root, double seconds) {
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const sim::ScenarioConfig scenario = sim::loadScenario("tiny");
  const sim::World world = sim::buildWorld(scenario);
  sim::writeWorldJson(root / "world.json", world, {"survey", "navigation"});
  sim::GenerateOptions options;
  options.max_duration_s = seconds;
  return dataset::PassDataset::open(sim::generatePass(scenario, world, 0, root, options).folder);
}

}  // namespace rivermap::test
