#include "shared/registration/lmeds_icp.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::registration {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Isometry3d expSe3(const Vector6d& delta) {  // first-order translation, exact rotation
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = delta.tail<3>();
  if (w.norm() > 1e-12) T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  T.translation() = delta.head<3>();
  return T;
}

}  // namespace

// Height residual t_z - h (d/dv = R row z) and tilt residual (R u).xy of the observed up axis u, with
// d(R exp(w) u)/dw = -R [u]x restricted to the map's x and y rows (u = e_z on calm water).
void LmedsIcp::addLevel(const Eigen::Isometry3d& T, const LevelObservation& level, Eigen::Matrix<double, 6, 6>& H,
                        Eigen::Matrix<double, 6, 1>& b) {
  const Eigen::Matrix3d R = T.linear();
  Eigen::Matrix<double, 1, 6> Jz = Eigen::Matrix<double, 1, 6>::Zero();
  Jz.leftCols<3>() = R.row(2);
  const double wz = 1.0 / (level.sigma_m * level.sigma_m);
  const double rz = T.translation().z() - level.map_z_m;
  H += wz * Jz.transpose() * Jz;
  b += wz * Jz.transpose() * rz;
  const Eigen::Matrix3d dUp = -R * skew(level.up_sensor);
  Eigen::Matrix<double, 2, 6> Jt = Eigen::Matrix<double, 2, 6>::Zero();
  Jt.rightCols<3>() = dUp.topRows<2>();
  const Eigen::Vector2d rt = (R * level.up_sensor).head<2>();
  const double wt = 1.0 / (level.sigma_rad * level.sigma_rad);
  H += wt * Jt.transpose() * Jt;
  b += wt * Jt.transpose() * rt;
}

std::array<double, 6> marginalSigmas(const Eigen::Matrix<double, 6, 6>& information) {
  // A regularisation at the unseen sigma keeps the inverse finite along what the scan cannot see.
  const Eigen::Matrix<double, 6, 6> regular =
      information + Eigen::Matrix<double, 6, 6>::Identity() / (kUnseenSigma * kUnseenSigma);
  const Eigen::Matrix<double, 6, 6> covariance = regular.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  std::array<double, 6> sigma{};
  for (int a = 0; a < 6; ++a) sigma[static_cast<std::size_t>(a)] = std::min(kUnseenSigma, std::sqrt(std::max(0.0, covariance(a, a))));
  return sigma;
}

IcpResult LmedsIcp::align(const std::vector<Eigen::Vector3d>& source, const PointMap& map, const Eigen::Isometry3d& initial_guess,
                          const LevelObservation* level) {
  IcpResult result;
  const LevelObservation calm{Eigen::Vector3d::UnitZ(), config_.level_height_m, config_.level_sigma_m, config_.level_sigma_rad};
  const LevelObservation* const used_level = level ? level : config_.level_prior ? &calm : nullptr;
  result.T_map_sensor = initial_guess;
  if (source.empty() || map.empty()) return result;
  Eigen::Isometry3d T = initial_guess;
  const bool plane = config_.metric == IcpMetric::kPointToPlane;
  for (int iteration = 1; iteration <= config_.max_iterations; ++iteration) {
    result.iterations = iteration;
    matched_source_.clear();
    matched_point_.clear();
    matched_normal_.clear();
    residuals_.clear();
    MapNeighbor neighbor;
    for (const auto& p : source) {
      const Eigen::Vector3d q = T * p;
      if (!map.nearest(q, neighbor)) continue;
      if (plane && config_.planes_only && neighbor.normal.isZero()) continue;
      // Point-to-plane where the map has a plane there, point-to-point elsewhere (edges, poles).
      matched_source_.push_back(p);
      matched_point_.push_back(neighbor.point);
      matched_normal_.push_back(neighbor.normal);
      const bool use_plane = plane && !neighbor.normal.isZero();
      residuals_.push_back(use_plane ? std::abs(neighbor.normal.dot(q - neighbor.point)) : (q - neighbor.point).norm());
    }
    const std::size_t n = residuals_.size();
    result.correspondences = n;
    if (n < 10) return result;
    // LMedS robust scale from the median squared residual.
    squared_.resize(n);
    for (std::size_t i = 0; i < n; ++i) squared_[i] = residuals_[i] * residuals_[i];
    std::nth_element(squared_.begin(), squared_.begin() + static_cast<std::ptrdiff_t>(n / 2), squared_.end());
    const double median = squared_[n / 2];
    const double scale = std::max(config_.min_scale_m, 1.4826 * (1.0 + 5.0 / static_cast<double>(n - 6)) * std::sqrt(median));
    const double threshold = config_.inlier_sigmas * scale;

    Matrix6d H = Matrix6d::Zero(), H_plane = Matrix6d::Zero();
    Vector6d b = Vector6d::Zero();
    std::size_t inliers = 0, planar = 0;
    double sum_squared = 0.0;
    const Eigen::Matrix3d R = T.linear();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = matched_source_[i];
      Eigen::Matrix<double, 3, 6> J;  // d(T exp(delta) p) / d delta = R [I, -[p]x]
      J.leftCols<3>() = R;
      J.rightCols<3>() = -R * skew(p);
      const Eigen::Vector3d& normal = matched_normal_[i];
      const bool has_plane = !normal.isZero();
      if (has_plane) {  // degeneracy is judged from the planes, whatever the metric
        const Eigen::Matrix<double, 1, 6> Jn = normal.transpose() * J;
        H_plane += Jn.transpose() * Jn;
        ++planar;
      }
      if (residuals_[i] > threshold) continue;
      ++inliers;
      sum_squared += residuals_[i] * residuals_[i];
      const Eigen::Vector3d e = T * p - matched_point_[i];
      if (plane && has_plane) {
        const Eigen::Matrix<double, 1, 6> Jn = normal.transpose() * J;
        H += Jn.transpose() * Jn;
        b += Jn.transpose() * normal.dot(e);
      } else {
        H += J.transpose() * J;
        b += J.transpose() * e;
      }
    }
    result.inliers = inliers;
    result.inlier_ratio = static_cast<double>(inliers) / static_cast<double>(source.size());
    result.rmse_m = inliers ? std::sqrt(sum_squared / static_cast<double>(inliers)) : 0.0;
    result.robust_scale_m = scale;
    result.information = H / (scale * scale);
    // The level prior is information too: with it, height is held at the water level, not at the motion
    // model's guess (walls alone leave z degenerate, and remapping would drop the prior's pull with it).
    if (used_level && planar > 0) {
      Vector6d unused = Vector6d::Zero();
      addLevel(T, *used_level, H_plane, unused);
    }
    result.degeneracy = analyzeDegeneracy(H_plane, planar, config_.degeneracy);
    if (inliers < 6) return result;
    // Prior towards the initial guess: residual = log(T_guess^-1 T) (first order), in the sensor frame.
    const Eigen::Isometry3d from_guess = initial_guess.inverse() * T;
    const Eigen::AngleAxisd turned(from_guess.rotation());
    Vector6d offset;
    offset << from_guess.translation(), turned.angle() * turned.axis();
    for (int a = 0; a < 6; ++a) {
      H(a, a) += config_.prior_information[static_cast<size_t>(a)];
      b(a) += config_.prior_information[static_cast<size_t>(a)] * offset(a);
    }
    if (used_level) addLevel(T, *used_level, H, b);
    Vector6d delta = H.ldlt().solve(-b);
    if (!delta.allFinite()) return result;
    if (config_.remap_degenerate) delta = result.degeneracy.projection * delta;
    T = T * expSe3(delta);
    result.T_map_sensor = T;
    if (delta.head<3>().norm() + delta.tail<3>().norm() < config_.convergence_m) {
      result.converged = true;
      break;
    }
  }
  return result;
}

}  // namespace rivermap::registration
