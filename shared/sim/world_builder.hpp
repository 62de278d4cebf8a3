#pragma once
// Builds the world of a scenario: reaches with revetment walls, bank features, buildings, bridges, the
// expressway. Deterministic for a given scenario and seed.
#include "shared/sim/scenario.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

/// Throws InputError when the scenario refers to unknown reaches or positions beyond a reach's end.
World buildWorld(const ScenarioConfig& scenario);

}  // namespace rivermap::sim
