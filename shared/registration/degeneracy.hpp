#pragma once
// Observability of each axis of a scan match, from the point-to-plane normal equations (also when the match
// itself is point-to-point: point-to-point equations are full rank even along a featureless wall, so they
// cannot show the degeneracy). Along a degenerate direction the update is removed ("solution remapping",
// Zhang, Kaess & Singh, ICRA 2016), so that direction keeps its prior (motion model or GNSS).
#include <Eigen/Core>
#include <array>

namespace rivermap::registration {

struct DegeneracyConfig {
  double rotation_scale_m = 10.0;        ///< 1 rad counts as this many metres when comparing axes
  /// Eigenvalue (sum over correspondences of squared normal components) below this: degenerate. 10 fully
  /// aligned planes with 3 cm noise pin a direction to ~1 cm; a featureless wall gives well under that.
  double min_information = 10.0;
};

struct DegeneracyReport {
  /// Normalized information along x, y, z [m], roll, pitch, yaw [scaled rad] of the sensor frame (0..1).
  std::array<double, 6> axis_information{};
  std::array<bool, 6> axis_degenerate{};   ///< the axis lies mostly in a degenerate direction
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();  ///< of the scaled H, ascending
  int degenerate_directions = 0;
  /// Projects an update (v [m], w [rad]) onto the well-constrained directions.
  Eigen::Matrix<double, 6, 6> projection = Eigen::Matrix<double, 6, 6>::Identity();
  bool degenerate() const { return degenerate_directions > 0; }
};

/// `H` are point-to-plane normal equations in the sensor frame over `count` correspondences.
DegeneracyReport analyzeDegeneracy(const Eigen::Matrix<double, 6, 6>& H, std::size_t count, const DegeneracyConfig& config);

}  // namespace rivermap::registration
