#pragma once
// One run of the GNSS receiver model over a scenario's survey pass (the boat's motion seed fixed at 41), for
// the receiver tests: the epochs' truth, the fixes, and where each fix puts the antenna in the map frame.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "shared/geo/map_projection.hpp"
#include "shared/sim/gnss_model.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim::test {

struct ReceiverRun {
  ScenarioConfig scenario;
  World world;
  BoatTrajectory boat = BoatTrajectory::generate(straightRoute({0, 0}, {0, 5}, 20.0), simplePass(), 0.0, 1);
  std::vector<nmea::GnssFix> fixes;
  std::vector<GnssEpochTruth> truth;
  std::vector<Eigen::Vector3d> reported_m;  ///< the fixes' positions in the map frame (NaN without one)
};

/// Runs the receiver (seed `model_seed`) of `scenario` (a name or a file) with `tweak` applied to its GNSS config.
inline ReceiverRun runReceiver(const std::string& scenario, unsigned model_seed,
                               const std::function<void(GnssConfig&)>& tweak = {}) {
  ReceiverRun run;
  run.scenario = loadScenario(scenario);
  if (tweak) tweak(run.scenario.gnss);
  run.world = buildWorld(run.scenario);
  const PassConfig& pass = run.scenario.passes[0];
  run.boat = BoatTrajectory::generate(buildRoute(run.world, pass), pass, parseUtc(pass.start_utc, "test"), 41);
  const RayCaster caster(run.world.boxes, 0);
  const geo::MapProjection projection(run.scenario.projection);
  GnssModel model(run.scenario.gnss, caster, projection, model_seed);
  model.run(run.boat, run.fixes, run.truth);
  for (const auto& fix : run.fixes)
    run.reported_m.push_back(fix.hasPosition()
                                 ? projection.toMap({fix.latitude_deg, fix.longitude_deg, fix.altitudeEllipsoidal_m()})
                                 : Eigen::Vector3d::Constant(std::nan("")));
  return run;
}

}  // namespace rivermap::sim::test
