#include "shared/registration/water_plane.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rivermap::registration {


std::optional<WaterPlane> WaterPlaneFinder::find(const std::vector<Eigen::Vector3d>& points_sensor,
                                                 const Eigen::Vector3d& up_sensor_guess, double height_guess_m) {
  const WaterPlaneConfig& c = config_;
  if (!up_sensor_guess.allFinite() || up_sensor_guess.norm() < 1e-9 || !std::isfinite(height_guess_m)) return std::nullopt;
  // The guessed level frame: the predicted up axis turned onto z, origin at the sensor.
  const Eigen::Matrix3d Q = Eigen::Quaterniond::FromTwoVectors(up_sensor_guess.normalized(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Columns (c.column_m square, over +-max_range_m) that hold structure above the water.
  const int side = static_cast<int>(std::ceil(2.0 * c.max_range_m / c.column_m));
  structure_.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), 0);
  const auto column = [&](const Eigen::Vector3d& q) {
    const int ix = std::clamp(static_cast<int>((q.x() + c.max_range_m) / c.column_m), 0, side - 1);
    const int iy = std::clamp(static_cast<int>((q.y() + c.max_range_m) / c.column_m), 0, side - 1);
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(side) + static_cast<std::size_t>(ix);
  };
  candidates_.clear();
  const double r2_min = c.min_range_m * c.min_range_m, r2_max = c.max_range_m * c.max_range_m;
  // The tilt is a few degrees at most: a point beyond this in the sensor frame is beyond max_range_m level.
  const double r2_reach = 1.01 * r2_max + 1.0;
  for (const Eigen::Vector3d& p : points_sensor) {
    if (!(p.head<2>().squaredNorm() <= r2_reach)) continue;  // also drops NaN
    Eigen::Vector3d q = Q * p;
    const double r2 = q.head<2>().squaredNorm();
    if (!(r2 >= r2_min && r2 <= r2_max)) continue;
    q.z() += height_guess_m;  // height above the expected water surface
    if (q.z() >= c.structure_min_m && q.z() <= c.structure_max_m) structure_[column(q)] = 1;
    else if (std::abs(q.z()) <= c.slab_m) candidates_.push_back(q);
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < candidates_.size(); ++i)
    if (!structure_[column(candidates_[i])]) candidates_[kept++] = candidates_[i];
  candidates_.resize(kept);
  if (candidates_.size() < c.min_points) return std::nullopt;

  // RANSAC for the water: of the near-horizontal planes through three candidates, the one with the most inliers
  // and (nearly) nothing below it. A pontoon deck or a beach can hold more points than the water, but the
  // water lies under them, and the LiDAR sees nothing below the water.
  Eigen::Vector3d plane = Eigen::Vector3d::Zero();  // z = a x + b y + d
  std::size_t best_inliers = 0;
  const double min_up = std::cos(c.max_tilt_change_rad);
  const std::size_t count = candidates_.size();
  for (int attempt = 0; attempt < c.ransac_attempts; ++attempt) {
    const auto pick = [&] {
      random_state_ = random_state_ * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<std::size_t>((random_state_ >> 33) % count);
    };
    const Eigen::Vector3d& p0 = candidates_[pick()];
    const Eigen::Vector3d& p1 = candidates_[pick()];
    const Eigen::Vector3d& p2 = candidates_[pick()];
    Eigen::Vector3d normal = (p1 - p0).cross(p2 - p0);
    if (normal.norm() < 1e-6) continue;
    normal.normalize();
    if (normal.z() < 0) normal = -normal;
    if (normal.z() < min_up) continue;
    std::size_t inliers = 0, below = 0;
    for (const Eigen::Vector3d& q : candidates_) {
      const double d = normal.dot(q - p0);
      if (std::abs(d) <= c.inlier_m) ++inliers;
      else if (d < -c.below_m) ++below;
    }
    if (inliers <= best_inliers || static_cast<double>(below) > c.max_below_fraction * static_cast<double>(inliers)) continue;
    best_inliers = inliers;
    plane = Eigen::Vector3d(-normal.x() / normal.z(), -normal.y() / normal.z(), normal.dot(p0) / normal.z());
  }
  if (best_inliers < c.min_points) return std::nullopt;
  // Least squares over the inliers, twice (the second time over the refined plane's inliers).
  for (int pass = 0; pass < 2; ++pass) {
    const double norm = std::sqrt(plane.x() * plane.x() + plane.y() * plane.y() + 1.0);
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Atz = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (const Eigen::Vector3d& q : candidates_) {
      const Eigen::Vector3d a(q.x(), q.y(), 1.0);
      if (std::abs(q.z() - a.dot(plane)) / norm > c.inlier_m) continue;
      AtA += a * a.transpose();
      Atz += a * q.z();
      ++used;
    }
    if (used < c.min_points) return std::nullopt;
    const Eigen::Vector3d refined = AtA.ldlt().solve(Atz);
    if (!refined.allFinite()) return std::nullopt;
    plane = refined;
  }
  std::size_t inliers = 0;
  // The final inliers: their spread and fit.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  double sum_squared = 0.0;
  const double norm = std::sqrt(plane.x() * plane.x() + plane.y() * plane.y() + 1.0);
  for (const Eigen::Vector3d& q : candidates_) {
    const double r = q.z() - (plane.x() * q.x() + plane.y() * q.y() + plane.z());
    if (std::abs(r) > c.inlier_m) continue;
    mean += q.head<2>();
    second += q.head<2>() * q.head<2>().transpose();
    sum_squared += r * r / (norm * norm);
    ++inliers;
  }
  if (inliers < c.min_points) return std::nullopt;
  const double n = static_cast<double>(inliers);
  mean /= n;
  const Eigen::Matrix2d covariance = second / n - mean * mean.transpose();
  const double smaller = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvalues()(0);
  WaterPlane out;
  out.points = inliers;
  out.rms_m = std::sqrt(sum_squared / n);
  if (!(smaller >= c.min_spread_m * c.min_spread_m) || out.rms_m > c.max_rms_m) return std::nullopt;
  const Eigen::Vector3d up_level = Eigen::Vector3d(-plane.x(), -plane.y(), 1.0) / norm;
  if (up_level.z() < min_up) return std::nullopt;
  // In the level frame the surface is z = a x + b y + (d - height_guess); the origin lies (height_guess - d) / norm
  // above it along the normal.
  out.up_sensor = Q.transpose() * up_level;
  out.height_m = (height_guess_m - plane.z()) / norm;
  if (std::abs(out.height_m - height_guess_m) > c.max_height_change_m) return std::nullopt;
  return out;
}

}  // namespace rivermap::registration
