#pragma once
// Pairs every estimated pose with ground truth at the same time. The estimate's stamps are kept (GT is
// interpolated to them) because the estimate is what is being judged; estimates that cannot be paired are
// counted, not silently dropped, so that a report shows how much of the run it covers.
#include <cstddef>
#include <vector>

#include "shared/core/trajectory.hpp"

namespace rivermap::eval {

/// GT gaps shorter than this are bridged by interpolation (a few dropped 10 Hz samples).
constexpr double kDefaultMaxGtGap_s = 0.25;

struct MatchedPose {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_gt = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_map_est = Eigen::Isometry3d::Identity();
};

struct Association {
  std::vector<MatchedPose> matches;  ///< in the estimate's time order
  std::size_t unmatched_count = 0;   ///< estimates outside the GT span or inside a GT gap >= max_gt_gap_s
};

Association associateByTime(const Trajectory& gt, const Trajectory& est, double max_gt_gap_s = kDefaultMaxGtGap_s);

}  // namespace rivermap::eval
