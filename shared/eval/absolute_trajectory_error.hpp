#pragma once
// Absolute trajectory error on positions, split into horizontal (xy) and vertical (|z|) because GNSS and
// LiDAR degrade them differently (a bridge deck hides the sky but leaves the banks in view).
#include <vector>

#include "shared/eval/error_stats.hpp"
#include "shared/eval/trajectory_association.hpp"

namespace rivermap::eval {

struct PositionError {
  double stamp_s = 0.0;
  double horizontal_m = 0.0;  ///< |xy(p_est - p_gt)|
  double vertical_m = 0.0;    ///< |z(p_est - p_gt)|
  double full_m = 0.0;        ///< |p_est - p_gt|
};

struct AteStats {
  ErrorStats horizontal_m;
  ErrorStats vertical_m;
  ErrorStats full_m;
};

PositionError positionError(const MatchedPose& match);
std::vector<PositionError> positionErrors(const std::vector<MatchedPose>& matches);
AteStats summarizeAte(const std::vector<PositionError>& errors);

}  // namespace rivermap::eval
