#include "shared/eval/absolute_trajectory_error.hpp"

#include <cmath>

namespace rivermap::eval {

PositionError positionError(const MatchedPose& match) {
  const Eigen::Vector3d delta = match.T_map_est.translation() - match.T_map_gt.translation();
  PositionError error;
  error.stamp_s = match.stamp_s;
  error.horizontal_m = delta.head<2>().norm();
  error.vertical_m = std::abs(delta.z());
  error.full_m = delta.norm();
  return error;
}

std::vector<PositionError> positionErrors(const std::vector<MatchedPose>& matches) {
  std::vector<PositionError> errors;
  errors.reserve(matches.size());
  for (const auto& match : matches) errors.push_back(positionError(match));
  return errors;
}

AteStats summarizeAte(const std::vector<PositionError>& errors) {
  std::vector<double> horizontal, vertical, full;
  horizontal.reserve(errors.size());
  vertical.reserve(errors.size());
  full.reserve(errors.size());
  for (const auto& error : errors) {
    horizontal.push_back(error.horizontal_m);
    vertical.push_back(error.vertical_m);
    full.push_back(error.full_m);
  }
  return {summarizeErrors(std::move(horizontal)), summarizeErrors(std::move(vertical)),
          summarizeErrors(std::move(full))};
}

}  // namespace rivermap::eval
