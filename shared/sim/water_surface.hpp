#pragma once
// The river's surface as a LiDAR sees it on one pass: a mean level with short waves on it (two trains of
// deep-water waves, 4-7 m long, moving at their own phase speed), and whether it returns anything that day (a
// calm, clean surface is a mirror that returns nothing).
#include <Eigen/Core>

namespace rivermap::sim {

struct WaterSurface {
  double level_m = 0.0;        ///< map-frame height of the mean surface
  double wave_height_m = 0.0;  ///< crest to trough of the highest waves; 0 = flat
  bool returns = true;         ///< false: no water return at all on this pass

  /// The surface height at map xy at time t [s].
  double heightAt(const Eigen::Vector2d& xy_m, double t_s) const;
  /// Range along the unit ray from `origin` (pointing down) to its first crossing with the wavy surface;
  /// `flat_range_m`, the range to the mean level, for a flat surface.
  double rangeTo(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double flat_range_m, double t_s) const;
};

}  // namespace rivermap::sim
