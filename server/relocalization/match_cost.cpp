#include "server/relocalization/match_cost.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::relocalization {

double robustCost(const std::vector<Eigen::Vector3d>& points, const registration::PointMap& map, const Eigen::Isometry3d& T,
                  double tau_m) {
  const double tau2 = tau_m * tau_m;
  double sum = 0.0;
  registration::MapNeighbor neighbor;
  for (const auto& p : points) {
    const Eigen::Vector3d q = T * p;
    if (!map.nearest(q, neighbor)) {
      sum += tau2;
      continue;
    }
    const double r = neighbor.normal.isZero() ? (q - neighbor.point).norm() : neighbor.normal.dot(q - neighbor.point);
    sum += std::min(r * r, tau2);
  }
  return sum / tau2;
}

Eigen::Isometry3d movedAlong(const Eigen::Isometry3d& T, const Eigen::Matrix<double, 6, 1>& direction, double d) {
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = d * direction.tail<3>();
  if (w.norm() > 1e-12) step.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  step.translation() = d * direction.head<3>();
  return T * step;
}

}  // namespace rivermap::relocalization
