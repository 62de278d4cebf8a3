#pragma once
// The boat's true motion over a pass: along the route at the pass's speeds (from rest or under way) with
// lateral wander, gentle yaw, a crab angle, a slow swell of roll and pitch within +-3 deg (at most 0.3 deg per
// 0.2 s) and, where configured, short waves and wakes (periods of 2-6 s) on top; stops and slow turns on the spot. Sampled at 200 Hz and
// interpolated, so every LiDAR firing gets its own pose.
#include <Eigen/Geometry>
#include <vector>

#include "shared/sim/polyline.hpp"
#include "shared/sim/scenario.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

/// The route of a pass as one smooth path, with the river width along it.
struct Route {
  Polyline path;
  std::vector<double> width_m;  ///< at each path sample
  double widthAt(double s_m) const;
};
Route buildRoute(const World& world, const PassConfig& pass);

struct BoatSample {
  double stamp_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< body origin, on the water line
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double travelled_m = 0.0;  ///< along the route
  double speed_mps = 0.0;
  double crab_rad = 0.0;     ///< the configured heading minus course over ground (without the yaw wiggle)
};

class BoatTrajectory {
 public:
  static BoatTrajectory generate(const Route& route, const PassConfig& pass, double start_stamp_s, unsigned seed);

  double startStamp() const { return samples_.front().stamp_s; }
  double endStamp() const { return samples_.back().stamp_s; }
  Eigen::Isometry3d T_map_body(double stamp_s) const;
  Eigen::Vector3d velocity_mps(double stamp_s) const;  ///< of the body origin, map frame
  double travelled_m(double stamp_s) const;
  const std::vector<BoatSample>& samples() const { return samples_; }

 private:
  size_t indexBefore(double stamp_s) const;
  std::vector<BoatSample> samples_;
  double rate_hz_ = 200.0;
};

}  // namespace rivermap::sim
