#pragma once
// The first seconds of the tiny scenario's survey pass, generated into `root` (with its world.json) for tests
// that need real sweeps and GNSS but not a whole pass.
#include <filesystem>

#include "shared/dataset/pass_dataset.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap::test {

/// The pass folder; `options` say how (its max_duration_s is set to `seconds`).
inline std::filesystem::path generateTinySurveyFolder(const std::filesystem::path& root, double seconds,
                                                      sim::GenerateOptions options = {}) {
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const sim::ScenarioConfig scenario = sim::loadScenario("tiny");
  const sim::World world = sim::buildWorld(scenario);
  sim::writeWorldJson(root / "world.json", world, {"survey", "navigation"});
  options.max_duration_s = seconds;
  return sim::generatePass(scenario, world, 0, root, options).folder;
}

inline dataset::PassDataset generateTinySurvey(const std::filesystem::path& root, double seconds) {
  return dataset::PassDataset::open(generateTinySurveyFolder(root, seconds));
}

}  // namespace rivermap::test
