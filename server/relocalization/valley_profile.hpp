#pragma once
// The profile of the robust match cost along the weakest direction of a match (along a revetment: the
// along-bank direction). Point-to-plane ICP hardly moves along a wall: the information there lives in which
// points fit at all (thin features, the ends of the visible wall), not in smooth residual gradients. So the
// pose is stepped along that direction and, at each step, the other five axes are re-optimized by a few
// constrained Gauss-Newton iterations (warm-started from the neighbouring step) before the robust cost
// sum min(r^2, tau^2) is evaluated: a profile likelihood. Its minimum is the answer along the direction; its
// rise beside the minimum says how well the direction is determined; a second minimum nearly as low, a
// little farther, makes it ambiguous.
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "shared/registration/point_map.hpp"

namespace rivermap::relocalization {

struct ValleyConfig {
  double step_m = 0.05;
  int half_steps = 10;           ///< the profile spans +-half_steps * step_m
  int iterations = 2;            ///< Gauss-Newton iterations of the other axes per step
  double tau_m = 0.10;           ///< robust cost truncation and Gauss-Newton inlier distance
  double evidence_offset_m = 0.10;  ///< the rise is read this far on both sides of the minimum
  double distinct_m = 0.30;      ///< another local minimum at least this far from the best is a second one
};

struct ValleyProfile {
  Eigen::Matrix<double, 6, 1> direction = Eigen::Matrix<double, 6, 1>::Zero();  ///< sensor-frame tangent
  std::vector<double> cost;              ///< points' worth (tau^2 units), index i at offset (i - half_steps) * step
  std::vector<Eigen::Isometry3d> poses;  ///< the re-optimized pose of each step
  int best = 0;                          ///< index of the minimum
  double best_offset_m = 0.0;            ///< refined by a parabola through the minimum and its neighbours
  Eigen::Isometry3d T_best = Eigen::Isometry3d::Identity();  ///< re-optimized pose at best_offset_m
  double evidence = 0.0;                 ///< min(cost(best +- evidence_offset)) - cost(best)
  double second_gap = 0.0;               ///< cost of the best distinct second minimum minus the best (inf: none)
  double second_offset_m = 0.0;
};

class ValleyProfiler {
 public:
  explicit ValleyProfiler(const ValleyConfig& config) : config_(config) {}

  /// `pull`: information per sensor axis towards T (the prior's z, roll, pitch; as LmedsIcp's prior),
  /// in the units of squared residuals. `direction` is the tangent to step along (x, y, yaw typically).
  const ValleyProfile& profile(const std::vector<Eigen::Vector3d>& points_sensor, const registration::PointMap& map,
                               const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& direction,
                               const std::array<double, 6>& pull);

  const ValleyConfig& config() const { return config_; }

 private:
  /// A few Gauss-Newton iterations on the axes orthogonal to the direction; returns the robust cost after.
  double reoptimize(const std::vector<Eigen::Vector3d>& points, const registration::PointMap& map, const Eigen::Isometry3d& T_ref,
                    Eigen::Isometry3d& T, const std::array<double, 6>& pull) const;

  ValleyConfig config_;
  ValleyProfile profile_;
  Eigen::Matrix<double, 6, 5> basis_ = Eigen::Matrix<double, 6, 5>::Zero();  ///< tangent directions orthogonal to `direction`
};

}  // namespace rivermap::relocalization
