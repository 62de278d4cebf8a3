#pragma once
// A human-readable description of a built world: reach lengths, bridges, the expressway, monotonous banks.
#include <string>

#include "shared/sim/scenario.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

std::string describeWorld(const ScenarioConfig& scenario, const World& world);

}  // namespace rivermap::sim
