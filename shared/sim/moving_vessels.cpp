#include "shared/sim/moving_vessels.hpp"

#include <algorithm>
#include <cmath>

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {
constexpr double kDraft_m = 0.3;
}

MovingVessels::MovingVessels(const World& world, const std::vector<VesselConfig>& vessels, double pass_start_s,
                             double water_level_m)
    : pass_start_s_(pass_start_s), water_level_m_(water_level_m) {
  for (std::size_t i = 0; i < vessels.size(); ++i) {
    const VesselConfig& v = vessels[i];
    const std::string where = "vessel " + std::to_string(i) + " on reach '" + v.reach + "'";
    const Reach* reach = nullptr;
    for (const auto& r : world.reaches)
      if (r.name == v.reach) reach = &r;
    if (reach == nullptr) throw InputError(where + ": no such reach");
    const double length = reach->centerline.length_m();
    if (std::min(v.from_s_m, v.to_s_m) < 0.0 || std::max(v.from_s_m, v.to_s_m) > length + 1e-6)
      throw InputError(where + ": leaves the reach (length " + std::to_string(length) + " m)");
    vessels_.push_back({v, reach});
  }
}

Box MovingVessels::hullAt(std::size_t index, double t_s) const {
  const Vessel& v = vessels_[index];
  const VesselConfig& c = v.config;
  const double sailed = std::max(0.0, t_s - pass_start_s_ - c.depart_s) * c.speed_mps;
  const double direction = c.to_s_m >= c.from_s_m ? 1.0 : -1.0;
  const double s = c.from_s_m + direction * std::min(sailed, std::abs(c.to_s_m - c.from_s_m));
  const Polyline& line = v.reach->centerline;
  Box hull;
  hull.center_m.head<2>() = line.pointAt(s) + c.lateral_m * line.normalAt(s);
  // height_m above the water, the draft below it.
  hull.center_m.z() = water_level_m_ + 0.5 * (c.height_m - kDraft_m);
  hull.half_extents_m = Eigen::Vector3d(0.5 * c.length_m, 0.5 * c.beam_m, 0.5 * (c.height_m + kDraft_m));
  hull.yaw_rad = line.headingAt(s) + (direction < 0.0 ? M_PI : 0.0);
  hull.surface = SurfaceClass::kMooredBoat;  // the same hull material
  return hull;
}

void MovingVessels::hullsAt(double t_s, std::vector<PreparedBox>& out) const {
  out.resize(vessels_.size());
  for (std::size_t i = 0; i < vessels_.size(); ++i) out[i] = PreparedBox::of(hullAt(i, t_s));
}

}  // namespace rivermap::sim
