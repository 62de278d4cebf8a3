#pragma once
// Named sets of model defaults that a scenario starts from ("profile"); its own fields then override them.
//  - "easy": the world the project was first measured on: receiver noise only (the reported sigma equals the
//    true one, FLOAT is white noise), no multipath, no clock offset.
//  - "river": receivers as they behave in a city river (docs/scenario-format.md, *Profiles*): multipath that
//    grows where the sky is blocked, a wandering FLOAT bias, wrong re-fixes, a reported sigma that is 0.5-2x
//    the true one, a 5 ms receiver-to-LiDAR clock offset; boats that crab up to 3 deg and roll and pitch in
//    short waves and wakes; LiDARs mounted 0.2 deg and 2 cm off their configured mount; trees, railings and
//    people on the bank tops.
#include <string>

#include "shared/sim/scenario.hpp"

namespace rivermap::sim {

struct ScenarioProfile {
  GnssConfig gnss;
  PassConfig pass;    ///< the defaults of every pass's motion
  LidarConfig lidar;  ///< the defaults of every LiDAR
  WorldConfig world;  ///< the defaults of the world's furniture (its reaches and structures come from the scenario)
};

/// Throws InputError naming `where` for an unknown profile.
ScenarioProfile scenarioProfile(const std::string& name, const std::string& where);

}  // namespace rivermap::sim
