#include "shared/eval/relative_pose_error.hpp"

#include <cmath>

namespace rivermap::eval {

namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

std::vector<double> cumulativePathLength_m(const std::vector<MatchedPose>& matches) {
  std::vector<double> length_m(matches.size(), 0.0);
  for (std::size_t k = 1; k < matches.size(); ++k)
    length_m[k] = length_m[k - 1] +
                  (matches[k].T_map_gt.translation() - matches[k - 1].T_map_gt.translation()).norm();
  return length_m;
}

}  // namespace

RelativeError relativeError(const MatchedPose& from, const MatchedPose& to, double path_length_m) {
  const Eigen::Isometry3d gt_motion = from.T_map_gt.inverse() * to.T_map_gt;
  const Eigen::Isometry3d est_motion = from.T_map_est.inverse() * to.T_map_est;
  const Eigen::Isometry3d E = gt_motion.inverse() * est_motion;
  RelativeError error;
  error.start_stamp_s = from.stamp_s;
  error.path_length_m = path_length_m;
  error.horizontal_m = E.translation().head<2>().norm();
  error.full_m = E.translation().norm();
  error.rotation_deg = Eigen::AngleAxisd(E.rotation()).angle() * kDegPerRad;
  return error;
}

std::vector<RelativeError> relativeErrors(const std::vector<MatchedPose>& matches, double distance_m) {
  const std::vector<double> length_m = cumulativePathLength_m(matches);
  std::vector<RelativeError> errors;
  std::size_t j = 0;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    // The end index only moves forward as the start does, since path length grows monotonically.
    if (j <= i) j = i + 1;
    while (j < matches.size() && length_m[j] - length_m[i] < distance_m) ++j;
    if (j == matches.size()) break;
    errors.push_back(relativeError(matches[i], matches[j], length_m[j] - length_m[i]));
  }
  return errors;
}

RpeStats summarizeRpe(const std::vector<RelativeError>& errors, double distance_m) {
  std::vector<double> horizontal, full, rotation;
  for (const auto& error : errors) {
    horizontal.push_back(error.horizontal_m);
    full.push_back(error.full_m);
    rotation.push_back(error.rotation_deg);
  }
  RpeStats stats;
  stats.distance_m = distance_m;
  stats.horizontal_m = summarizeErrors(std::move(horizontal));
  stats.full_m = summarizeErrors(std::move(full));
  stats.rotation_deg = summarizeErrors(std::move(rotation));
  return stats;
}

}  // namespace rivermap::eval
