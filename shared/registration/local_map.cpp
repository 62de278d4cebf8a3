#include "shared/registration/local_map.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

namespace rivermap::registration {

LocalMap::LocalMap(const LocalMapConfig& config) : config_(config), inverse_size_(1.0 / config.voxel_size_m) {
  voxels_.reserve(1 << 16);
}

void LocalMap::insert(const std::vector<Eigen::Vector3d>& points) {
  const double min_spacing2 = config_.min_point_spacing_m * config_.min_point_spacing_m;
  for (const auto& p : points) {
    Voxel& voxel = voxels_[voxelOf(p, inverse_size_)];
    bool crowded = false;
    for (const auto& q : voxel.points) crowded = crowded || (q - p).squaredNorm() < min_spacing2;
    if (crowded) continue;
    if (voxel.points.capacity() == 0) voxel.points.reserve(static_cast<size_t>(config_.max_points_per_voxel));
    if (static_cast<int>(voxel.points.size()) < config_.max_points_per_voxel) {
      voxel.points.push_back(p);
    } else {  // full: the newest point replaces the oldest, so the map follows the latest (corrected) poses
      voxel.points[voxel.oldest] = p;
      voxel.oldest = (voxel.oldest + 1) % voxel.points.size();
    }
    if (!voxel.dirty) {
      voxel.dirty = true;
      touched_.push_back(&voxel);  // element pointers of an unordered_map survive rehashing
    }
  }
  // One plane fit per changed voxel and sweep, not one per inserted point.
  for (Voxel* voxel : touched_) {
    if (voxel->points.size() >= 5) refreshNormal(*voxel);
    voxel->dirty = false;
  }
  touched_.clear();
}

// Plane normal from the voxel's points: smallest eigenvector of their covariance, if clearly planar.
void LocalMap::refreshNormal(Voxel& voxel) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : voxel.points) mean += p;
  mean /= static_cast<double>(voxel.points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : voxel.points) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d values = solver.eigenvalues() / static_cast<double>(voxel.points.size());  // ascending
  // A plane needs spread in two directions: points along one scan line (a single ring crossing the voxel)
  // leave the normal free to turn about the line, and a normal guessed from them biases the match.
  constexpr double kMinSpread_m2 = 0.08 * 0.08;
  const bool planar = values(1) > kMinSpread_m2 && values(0) < 0.1 * values(1);
  voxel.normal = planar ? Eigen::Vector3d(solver.eigenvectors().col(0)) : Eigen::Vector3d::Zero();
}

void LocalMap::removeFarFrom(const Eigen::Vector3d& position) {
  const double max2 = config_.max_distance_m * config_.max_distance_m;
  for (auto it = voxels_.begin(); it != voxels_.end();) {
    if ((it->second.points.front() - position).squaredNorm() > max2) it = voxels_.erase(it);
    else ++it;
  }
}

bool LocalMap::nearest(const Eigen::Vector3d& query, MapNeighbor& neighbor) const {
  // The 2x2x2 voxels around the query's nearest voxel corner hold every point within half a voxel of it:
  // 8 lookups instead of 27, and matches farther than that are not worth having.
  const VoxelKey center = voxelOf(query, inverse_size_);
  const auto side = [&](double v, std::int32_t cell) { return v * inverse_size_ - cell < 0.5 ? -1 : 1; };
  const int sx = side(query.x(), center.x), sy = side(query.y(), center.y), sz = side(query.z(), center.z);
  double best = std::numeric_limits<double>::infinity();
  const Voxel* best_voxel = nullptr;
  const Eigen::Vector3d* best_point = nullptr;
  for (int dx = 0; dx <= 1; ++dx)
    for (int dy = 0; dy <= 1; ++dy)
      for (int dz = 0; dz <= 1; ++dz) {
        const auto it = voxels_.find({center.x + dx * sx, center.y + dy * sy, center.z + dz * sz});
        if (it == voxels_.end()) continue;
        for (const auto& p : it->second.points) {
          const double d2 = (p - query).squaredNorm();
          if (d2 < best) best = d2, best_voxel = &it->second, best_point = &p;
        }
      }
  if (!best_point) return false;
  neighbor.point = *best_point;
  neighbor.normal = best_voxel->normal;
  neighbor.distance_m = std::sqrt(best);
  return true;
}

std::size_t LocalMap::pointCount() const {
  std::size_t n = 0;
  for (const auto& [key, voxel] : voxels_) n += voxel.points.size();
  return n;
}

}  // namespace rivermap::registration
