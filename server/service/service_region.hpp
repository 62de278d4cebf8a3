#pragma once
// The part of the river network one server answers for (docs/service.md, "Regions"): a rectangle in map
// x, y, half-open, [min_m, max_m). Every server of a fleet reads every boat's uploads (partition boat/*);
// each answers those whose prior lies in its region and leaves the others to their region's server, so a
// boat crossing a border is answered by the next server from its first upload there, with no handover
// message at all. Regions that tile the map without overlap answer each upload exactly once.
#include <Eigen/Core>
#include <string>

namespace rivermap::service {

struct ServiceRegion {
  bool bounded = false;  ///< false: the whole map (one server)
  Eigen::Vector2d min_m = Eigen::Vector2d::Zero(), max_m = Eigen::Vector2d::Zero();

  /// Whether a position (map x, y) is this server's; a non-finite one is nobody's but an unbounded server's.
  bool contains(const Eigen::Vector2d& p_m) const {
    if (!bounded) return true;
    return p_m.allFinite() && p_m.x() >= min_m.x() && p_m.y() >= min_m.y() && p_m.x() < max_m.x() && p_m.y() < max_m.y();
  }
};

/// "X0:Y0:X1:Y1" in metres (map frame); throws InputError naming `what` and the field.
ServiceRegion parseServiceRegion(const std::string& text, const std::string& what = "--region");
std::string describe(const ServiceRegion& region);

}  // namespace rivermap::service
