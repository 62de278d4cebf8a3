#include "shared/eval/trajectory_association.hpp"

#include "shared/eval/pose_interpolation.hpp"

namespace rivermap::eval {

Association associateByTime(const Trajectory& gt, const Trajectory& est, double max_gt_gap_s) {
  Association association;
  association.matches.reserve(est.size());
  for (const auto& pose : est) {
    const auto T_map_gt = interpolatePose(gt, pose.stamp_s, max_gt_gap_s);
    if (!T_map_gt) {
      ++association.unmatched_count;
      continue;
    }
    association.matches.push_back({pose.stamp_s, *T_map_gt, pose.T_map_frame});
  }
  return association;
}

}  // namespace rivermap::eval
