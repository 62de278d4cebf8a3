#include "server/relocalization/valley_profile.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "server/relocalization/match_cost.hpp"

namespace rivermap::relocalization {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
constexpr double kRotationScale_m = 10.0;  // 1 rad counts as 10 m when building the orthogonal axes

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Vector6d logOf(const Eigen::Isometry3d& T) {  // first order, as LmedsIcp's prior
  const Eigen::AngleAxisd turned(T.rotation());
  Vector6d v;
  v << T.translation(), turned.angle() * turned.axis();
  return v;
}

}  // namespace

double ValleyProfiler::reoptimize(const std::vector<Eigen::Vector3d>& points, const registration::PointMap& map,
                                  const Eigen::Isometry3d& T_ref, Eigen::Isometry3d& T, const std::array<double, 6>& pull) const {
  const double tau = config_.tau_m;
  registration::MapNeighbor neighbor;
  for (int iteration = 0; iteration < config_.iterations; ++iteration) {
    Matrix6d H = Matrix6d::Zero();
    Vector6d b = Vector6d::Zero();
    const Eigen::Matrix3d R = T.linear();
    for (const auto& p : points) {
      const Eigen::Vector3d q = T * p;
      if (!map.nearest(q, neighbor)) continue;
      Eigen::Matrix<double, 3, 6> J;  // d(T exp(delta) p) / d delta
      J.leftCols<3>() = R;
      J.rightCols<3>() = -R * skew(p);
      const Eigen::Vector3d e = q - neighbor.point;
      if (!neighbor.normal.isZero()) {
        const double r = neighbor.normal.dot(e);
        if (std::abs(r) > tau) continue;
        const Eigen::Matrix<double, 1, 6> Jn = neighbor.normal.transpose() * J;
        H += Jn.transpose() * Jn;
        b += Jn.transpose() * r;
      } else {
        if (e.norm() > tau) continue;
        H += J.transpose() * J;
        b += J.transpose() * e;
      }
    }
    // The prior holds z, roll and pitch (unobservable in a height band) where the reference has them.
    const Vector6d offset = logOf(T_ref.inverse() * T);
    for (int a = 2; a <= 4; ++a) {
      H(a, a) += pull[static_cast<std::size_t>(a)];
      b(a) += pull[static_cast<std::size_t>(a)] * offset(a);
    }
    const Eigen::Matrix<double, 5, 5> Hr = basis_.transpose() * H * basis_;
    const Eigen::Matrix<double, 5, 1> br = basis_.transpose() * b;
    const Eigen::Matrix<double, 5, 1> alpha = Hr.ldlt().solve(-br);
    if (!alpha.allFinite()) break;
    const Vector6d delta = basis_ * alpha;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w = delta.tail<3>();
    if (w.norm() > 1e-12) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    step.translation() = delta.head<3>();
    T = T * step;
  }
  return robustCost(points, map, T, tau);
}

const ValleyProfile& ValleyProfiler::profile(const std::vector<Eigen::Vector3d>& points, const registration::PointMap& map,
                                             const Eigen::Isometry3d& T, const Vector6d& direction, const std::array<double, 6>& pull) {
  ValleyProfile& p = profile_;
  p.direction = direction;
  const int h = config_.half_steps, n = 2 * h + 1;
  p.cost.assign(static_cast<std::size_t>(n), 0.0);
  p.poses.assign(static_cast<std::size_t>(n), T);
  // Axes orthogonal to the direction (rotations scaled to metres so that "orthogonal" means something).
  Vector6d scale;
  scale << 1, 1, 1, kRotationScale_m, kRotationScale_m, kRotationScale_m;
  const Vector6d u = (scale.asDiagonal() * direction).normalized();
  const Eigen::HouseholderQR<Vector6d> qr(u);
  const Matrix6d Q = qr.householderQ();
  basis_ = scale.cwiseInverse().asDiagonal() * Q.rightCols<5>();

  Eigen::Isometry3d center = T;
  p.cost[static_cast<std::size_t>(h)] = reoptimize(points, map, T, center, pull);
  p.poses[static_cast<std::size_t>(h)] = center;
  for (const int side : {+1, -1}) {  // outwards from the centre, each step warm-started from the last
    Eigen::Isometry3d current = center;
    for (int k = 1; k <= h; ++k) {
      current = movedAlong(current, direction, side * config_.step_m);
      const auto i = static_cast<std::size_t>(h + side * k);
      p.cost[i] = reoptimize(points, map, T, current, pull);
      p.poses[i] = current;
    }
  }
  p.best = static_cast<int>(std::min_element(p.cost.begin(), p.cost.end()) - p.cost.begin());
  const auto at = [&](int i) { return p.cost[static_cast<std::size_t>(std::clamp(i, 0, n - 1))]; };
  // A parabola through the minimum and its neighbours places it between the steps.
  double fraction = 0.0;
  if (p.best > 0 && p.best < n - 1) {
    const double a = at(p.best - 1), c = at(p.best), d = at(p.best + 1), curvature = a - 2 * c + d;
    if (curvature > 1e-9) fraction = std::clamp(0.5 * (a - d) / curvature, -0.5, 0.5);
  }
  p.best_offset_m = (p.best - h + fraction) * config_.step_m;
  p.T_best = movedAlong(p.poses[static_cast<std::size_t>(p.best)], direction, fraction * config_.step_m);
  reoptimize(points, map, T, p.T_best, pull);
  const int k = std::max(1, static_cast<int>(std::lround(config_.evidence_offset_m / config_.step_m)));
  p.evidence = std::min(at(p.best - k), at(p.best + k)) - at(p.best);
  // The best other local minimum at least distinct_m away.
  p.second_gap = std::numeric_limits<double>::infinity();
  const int apart = static_cast<int>(std::ceil(config_.distinct_m / config_.step_m));
  for (int i = 0; i < n; ++i) {
    if (std::abs(i - p.best) < apart) continue;
    const bool local = at(i) <= at(i - 1) && at(i) <= at(i + 1);
    if (local && at(i) - at(p.best) < p.second_gap) {
      p.second_gap = at(i) - at(p.best);
      p.second_offset_m = (i - h) * config_.step_m;
    }
  }
  return p;
}

}  // namespace rivermap::relocalization
