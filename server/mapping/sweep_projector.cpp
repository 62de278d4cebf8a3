#include "server/mapping/sweep_projector.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::mapping {

SweepProjector::SweepProjector(double min_range_m, double max_range_m)
    : min_range_m_(min_range_m), max_range_m_(max_range_m) {}

void SweepProjector::project(const io::LidarCloud& cloud, const Eigen::Isometry3d& T_map_lidar_start,
                             const Eigen::Isometry3d& T_map_lidar_end, double sweep_duration_s, ProjectedSweep& out) {
  out.clear();
  const Eigen::Quaterniond q_start(T_map_lidar_start.rotation()), q_end(T_map_lidar_end.rotation());
  for (int k = 0; k <= kSlices; ++k) {
    const double u = static_cast<double>(k) / kSlices;
    rotation_[static_cast<std::size_t>(k)] = q_start.slerp(u, q_end).toRotationMatrix();
    translation_[static_cast<std::size_t>(k)] =
        (1.0 - u) * T_map_lidar_start.translation() + u * T_map_lidar_end.translation();
  }
  const double inverse_duration = sweep_duration_s > 0.0 ? 1.0 / sweep_duration_s : 0.0;
  const double min_r2 = min_range_m_ * min_range_m_, max_r2 = max_range_m_ * max_range_m_;
  for (const auto& point : cloud) {
    const Eigen::Vector3d p(point.x, point.y, point.z);
    const double r2 = p.squaredNorm();
    if (!std::isfinite(r2) || r2 <= 0.0 || r2 < min_r2 || r2 > max_r2) continue;
    const double s = std::clamp(static_cast<double>(point.t) * inverse_duration, 0.0, 1.0) * kSlices;
    const int k = std::min(static_cast<int>(s), kSlices - 1);
    const double a = s - k;
    const auto i = static_cast<std::size_t>(k);
    const Eigen::Vector3d p0 = rotation_[i] * p + translation_[i];
    const Eigen::Vector3d p1 = rotation_[i + 1] * p + translation_[i + 1];
    out.points_map.push_back(p0 + a * (p1 - p0));
    out.origins_map.push_back(translation_[i] + a * (translation_[i + 1] - translation_[i]));
    out.range_m.push_back(static_cast<float>(std::sqrt(r2)));
  }
}

}  // namespace rivermap::mapping
