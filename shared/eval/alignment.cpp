#include "shared/eval/alignment.hpp"

#include <Eigen/Geometry>

namespace rivermap::eval {

Eigen::Isometry3d estimateSe3Alignment(const std::vector<MatchedPose>& matches) {
  if (matches.size() < 3) return Eigen::Isometry3d::Identity();
  const auto n = static_cast<Eigen::Index>(matches.size());
  Eigen::Matrix3Xd est_positions(3, n);
  Eigen::Matrix3Xd gt_positions(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    est_positions.col(i) = matches[static_cast<std::size_t>(i)].T_map_est.translation();
    gt_positions.col(i) = matches[static_cast<std::size_t>(i)].T_map_gt.translation();
  }
  // Eigen implements Umeyama's closed form (SVD of the cross-covariance, with the reflection fix).
  const Eigen::Matrix4d T = Eigen::umeyama(est_positions, gt_positions, /*with_scaling=*/false);
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();
  T_gt_est.linear() = T.topLeftCorner<3, 3>();
  T_gt_est.translation() = T.topRightCorner<3, 1>();
  return T_gt_est;
}

void applyAlignment(const Eigen::Isometry3d& T_gt_est, std::vector<MatchedPose>& matches) {
  for (auto& match : matches) match.T_map_est = T_gt_est * match.T_map_est;
}

}  // namespace rivermap::eval
