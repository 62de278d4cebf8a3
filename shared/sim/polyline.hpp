#pragma once
// A 2D path parameterised by arc length: river centrelines and boat routes. Samples are dense (about 1 m),
// so linear interpolation between them is smooth enough for the walls and the boat.
#include <Eigen/Core>
#include <vector>

namespace rivermap::sim {

class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Eigen::Vector2d> points);

  /// Catmull-Rom spline through control points, resampled every `step_m`.
  static Polyline smoothThrough(const std::vector<Eigen::Vector2d>& control_points, double step_m);

  double length_m() const { return arc_m_.empty() ? 0.0 : arc_m_.back(); }
  bool empty() const { return points_.size() < 2; }
  Eigen::Vector2d pointAt(double s_m) const;
  Eigen::Vector2d tangentAt(double s_m) const;  ///< unit
  Eigen::Vector2d normalAt(double s_m) const;   ///< unit, to the left of the direction of travel
  double headingAt(double s_m) const;           ///< rad, counter-clockwise from +x
  /// Arc length of the point on the path nearest to `p`, and the distance to it.
  double project(const Eigen::Vector2d& p, double* distance_m = nullptr) const;

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  Polyline reversed() const;
  Polyline slice(double s_begin_m, double s_end_m) const;  ///< reversed when s_end < s_begin
  void append(const Polyline& tail);                     ///< joins tail's start to this end

 private:
  size_t segmentAt(double s_m) const;
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> arc_m_;
};

}  // namespace rivermap::sim
