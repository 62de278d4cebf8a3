#include "shared/eval/pose_interpolation.hpp"

#include <algorithm>

namespace rivermap::eval {

namespace {

Eigen::Isometry3d blend(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double fraction) {
  const Eigen::Quaterniond qa(a.rotation());
  const Eigen::Quaterniond qb(b.rotation());
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = qa.slerp(fraction, qb).toRotationMatrix();
  result.translation() = (1.0 - fraction) * a.translation() + fraction * b.translation();
  return result;
}

}  // namespace

std::optional<Eigen::Isometry3d> interpolatePose(const Trajectory& trajectory, double stamp_s, double max_gap_s) {
  if (trajectory.empty() || stamp_s < trajectory.front().stamp_s || stamp_s > trajectory.back().stamp_s)
    return std::nullopt;
  // First sample at or after stamp_s; it exists because stamp_s <= the last stamp.
  const auto after = std::lower_bound(trajectory.begin(), trajectory.end(), stamp_s,
                                      [](const StampedPose& pose, double t) { return pose.stamp_s < t; });
  if (after->stamp_s == stamp_s) return after->T_map_frame;
  const auto before = std::prev(after);
  const double gap_s = after->stamp_s - before->stamp_s;
  if (gap_s >= max_gap_s) return std::nullopt;
  return blend(before->T_map_frame, after->T_map_frame, (stamp_s - before->stamp_s) / gap_s);
}

}  // namespace rivermap::eval
