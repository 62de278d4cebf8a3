#pragma once
// The fine stage's robust cost of a pose: the sum over the scan points of min(r^2, tau^2) (r: point-to-plane
// residual where the map has a plane, point-to-point elsewhere; a point without a map neighbour costs
// tau^2), in units of tau^2, "how many points' worth" of misfit.
#include <Eigen/Geometry>
#include <vector>

#include "shared/registration/point_map.hpp"

namespace rivermap::relocalization {

double robustCost(const std::vector<Eigen::Vector3d>& points_sensor, const registration::PointMap& map,
                  const Eigen::Isometry3d& T_map_sensor, double tau_m);

/// T exp(d * direction) for a sensor-frame tangent direction (v [m], w [rad]).
Eigen::Isometry3d movedAlong(const Eigen::Isometry3d& T_map_sensor, const Eigen::Matrix<double, 6, 1>& direction, double d);

}  // namespace rivermap::relocalization
