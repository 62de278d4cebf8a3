#pragma once
// Relative pose error over a travelled distance: how much the estimate drifts while the boat covers d metres
// of river, independent of where the error started. Distances are measured along the GT path, not in time,
// because a boat waiting at a lock would otherwise dilute the drift per metre.
#include <vector>

#include "shared/eval/error_stats.hpp"
#include "shared/eval/trajectory_association.hpp"

namespace rivermap::eval {

/// Error E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j) of one pair i < j, j the first pose at which the GT
/// path length from i reaches the distance. Translations are in the frame of GT pose j.
struct RelativeError {
  double start_stamp_s = 0.0;  ///< stamp of pose i; sections classify a pair by its start
  double path_length_m = 0.0;  ///< GT path length from i to j (>= the requested distance)
  double horizontal_m = 0.0;   ///< |xy(t_E)|
  double full_m = 0.0;         ///< |t_E|
  double rotation_deg = 0.0;   ///< angle of R_E
};

struct RpeStats {
  double distance_m = 0.0;
  ErrorStats horizontal_m;
  ErrorStats full_m;
  ErrorStats rotation_deg;
};

RelativeError relativeError(const MatchedPose& from, const MatchedPose& to, double path_length_m);

/// All pairs for `distance_m`; path length is summed over the GT positions of consecutive matches.
std::vector<RelativeError> relativeErrors(const std::vector<MatchedPose>& matches, double distance_m);

RpeStats summarizeRpe(const std::vector<RelativeError>& errors, double distance_m);

}  // namespace rivermap::eval
