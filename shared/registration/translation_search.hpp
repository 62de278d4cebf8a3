#pragma once
// A coarse search for the translation of a scan against a map, for when the initial guess is not good enough
// for ICP: a sensor already moving when the odometry starts (its velocity unknown, e.g. a real capture without
// GNSS) is a metre or more from the motion model's zero-motion guess, farther than ICP's correspondences reach
// (half a local-map voxel), so ICP sees only the surfaces along the motion and holds the rest at the guess.
// Candidates on a horizontal grid around the guess (map x, y; orientation kept) are scored by a truncated
// quadratic of the point-to-plane (point-to-point where the map has no plane) distances of a subsample; a
// coarse grid is refined once around its best cell. Ties go to the candidate nearest the guess, so a scan that
// cannot see an axis leaves it at the guess.
#include <Eigen/Geometry>
#include <vector>

#include "shared/registration/point_map.hpp"

namespace rivermap::registration {

struct TranslationSearchConfig {
  double radius_m = 2.0;        ///< candidates within this of the guess in x and y [m]
  double coarse_step_m = 0.4;   ///< grid step of the first pass (below a local-map voxel, so every cell matches) [m]
  double fine_step_m = 0.1;     ///< grid step of the refinement around the best coarse cell [m]
  double truncation_m = 0.3;    ///< a point's cost is min(r^2, truncation^2) [m]
  int max_points = 400;         ///< subsample of the scan used for scoring
};

struct TranslationSearchResult {
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  double cost = 0.0;           ///< mean truncated squared distance at the best candidate [m^2]
  double guess_cost = 0.0;     ///< the same at the guess [m^2]
  int candidates = 0;
};

/// `source` in the sensor frame; returns the guess unchanged (cost = guess_cost) for an empty map or scan.
TranslationSearchResult searchTranslation(const std::vector<Eigen::Vector3d>& source, const PointMap& map,
                                          const Eigen::Isometry3d& guess, const TranslationSearchConfig& config = {});

}  // namespace rivermap::registration
