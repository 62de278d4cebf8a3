#pragma once
// Other vessels moving in the river during a pass: each sails along a reach's centreline (at a lateral offset)
// from one arc length to another at its speed, leaving at a given time after the pass starts; before that it
// lies at its start (a tour boat at its mooring), after arriving it stays. Their hulls are boxes the LiDARs see
// at each firing's time; they are not part of the static world (world.json), as they are not part of a map.
#include <string>
#include <vector>

#include "shared/sim/ray_caster.hpp"
#include "shared/sim/scenario.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

class MovingVessels {
 public:
  MovingVessels() = default;
  MovingVessels(const World& world, const std::vector<VesselConfig>& vessels, double pass_start_s, double water_level_m);

  bool empty() const { return vessels_.empty(); }
  /// The hulls at time t [UTC s], ready to intersect; `out` is resized (its capacity reused).
  void hullsAt(double t_s, std::vector<PreparedBox>& out) const;
  /// One hull as a box (map frame) at time t: for tests and the ground truth.
  Box hullAt(std::size_t vessel, double t_s) const;
  std::size_t size() const { return vessels_.size(); }

 private:
  struct Vessel {
    VesselConfig config;
    const Reach* reach = nullptr;
  };
  std::vector<Vessel> vessels_;
  double pass_start_s_ = 0.0, water_level_m_ = 0.0;
};

}  // namespace rivermap::sim
