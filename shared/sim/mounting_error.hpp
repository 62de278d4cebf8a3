#pragma once
// A LiDAR is never mounted exactly where its configuration says: the true mount differs from the configured
// one by a calibration error (about 0.2 deg and 2 cm on a carefully calibrated boat). The error is fixed for a
// sensor on its boat, so it is drawn from the scenario seed and the sensor's name, not per pass.
#include <Eigen/Geometry>

#include "shared/sim/scenario.hpp"

namespace rivermap::sim {

/// T_body_sensor as the sensor really sits: the configured mount times a rotation of `mounting_error_deg`
/// about a random axis and a shift of `mounting_error_m` in a random direction (the configured mount itself
/// when both are 0).
Eigen::Isometry3d trueMounting(const LidarConfig& lidar, unsigned scenario_seed);

}  // namespace rivermap::sim
