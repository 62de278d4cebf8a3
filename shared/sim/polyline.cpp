#include "shared/sim/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rivermap::sim {

Polyline::Polyline(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  // Drop repeated points: zero-length segments have no tangent.
  points_.erase(std::unique(points_.begin(), points_.end(),
                            [](const auto& a, const auto& b) { return (a - b).norm() < 1e-9; }),
                points_.end());
  arc_m_.resize(points_.size(), 0.0);
  for (size_t i = 1; i < points_.size(); ++i) arc_m_[i] = arc_m_[i - 1] + (points_[i] - points_[i - 1]).norm();
}

Polyline Polyline::smoothThrough(const std::vector<Eigen::Vector2d>& control, double step_m) {
  if (control.size() < 2) return Polyline(control);
  std::vector<Eigen::Vector2d> dense;
  for (size_t i = 0; i + 1 < control.size(); ++i) {
    const Eigen::Vector2d p0 = control[i == 0 ? 0 : i - 1], p1 = control[i], p2 = control[i + 1];
    const Eigen::Vector2d p3 = control[std::min(i + 2, control.size() - 1)];
    const int steps = std::max(2, static_cast<int>(std::ceil((p2 - p1).norm() / (0.25 * step_m))));
    for (int k = 0; k < steps; ++k) {
      const double u = static_cast<double>(k) / steps, u2 = u * u, u3 = u2 * u;
      dense.push_back(0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u2 +
                             (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u3));
    }
  }
  dense.push_back(control.back());
  const Polyline fine(dense);
  std::vector<Eigen::Vector2d> resampled;
  const int count = std::max(1, static_cast<int>(std::round(fine.length_m() / step_m)));
  for (int k = 0; k <= count; ++k) resampled.push_back(fine.pointAt(fine.length_m() * k / count));
  return Polyline(resampled);
}

size_t Polyline::segmentAt(double s_m) const {
  const auto it = std::upper_bound(arc_m_.begin(), arc_m_.end(), s_m);
  const size_t index = static_cast<size_t>(std::max<std::ptrdiff_t>(1, it - arc_m_.begin()));
  return std::min(index, points_.size() - 1) - 1;
}

Eigen::Vector2d Polyline::pointAt(double s_m) const {
  if (points_.size() == 1) return points_[0];
  s_m = std::clamp(s_m, 0.0, length_m());
  const size_t i = segmentAt(s_m);
  const double span = arc_m_[i + 1] - arc_m_[i];
  const double u = span > 0.0 ? (s_m - arc_m_[i]) / span : 0.0;
  return points_[i] + u * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d Polyline::tangentAt(double s_m) const {
  // Central difference over +-1 m gives a tangent that turns smoothly at the sample points.
  const double h = std::min(1.0, 0.5 * length_m());
  const double a = std::clamp(s_m - h, 0.0, length_m()), b = std::clamp(s_m + h, 0.0, length_m());
  const Eigen::Vector2d d = pointAt(b) - pointAt(a);
  return d.norm() > 0.0 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1.0, 0.0);
}

Eigen::Vector2d Polyline::normalAt(double s_m) const {
  const Eigen::Vector2d t = tangentAt(s_m);
  return {-t.y(), t.x()};
}

double Polyline::headingAt(double s_m) const {
  const Eigen::Vector2d t = tangentAt(s_m);
  return std::atan2(t.y(), t.x());
}

double Polyline::project(const Eigen::Vector2d& p, double* distance_m) const {
  double best_s = 0.0, best_d2 = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d ab = points_[i + 1] - points_[i];
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - points_[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (points_[i] + u * ab - p).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = arc_m_[i] + u * std::sqrt(len2);
    }
  }
  if (distance_m) *distance_m = std::sqrt(best_d2);
  return best_s;
}

Polyline Polyline::reversed() const { return Polyline(std::vector<Eigen::Vector2d>(points_.rbegin(), points_.rend())); }

Polyline Polyline::slice(double s_begin_m, double s_end_m) const {
  const bool backwards = s_end_m < s_begin_m;
  const double a = std::clamp(std::min(s_begin_m, s_end_m), 0.0, length_m());
  const double b = std::clamp(std::max(s_begin_m, s_end_m), 0.0, length_m());
  std::vector<Eigen::Vector2d> out{pointAt(a)};
  for (size_t i = 0; i < points_.size(); ++i)
    if (arc_m_[i] > a && arc_m_[i] < b) out.push_back(points_[i]);
  out.push_back(pointAt(b));
  Polyline piece(out);
  return backwards ? piece.reversed() : piece;
}

void Polyline::append(const Polyline& tail) {
  std::vector<Eigen::Vector2d> joined = points_;
  joined.insert(joined.end(), tail.points_.begin(), tail.points_.end());
  *this = Polyline(joined);
}

}  // namespace rivermap::sim
