#pragma once
// Ground truth at an arbitrary time: linear in position, slerp in rotation. Interpolating across a long gap
// would invent a path the boat may not have taken, so gaps of max_gap_s or more yield no pose.
#include <optional>

#include "shared/core/trajectory.hpp"

namespace rivermap::eval {

/// The pose of `trajectory` (sorted by time) at `stamp_s`; nullopt outside its span or when the two samples
/// around `stamp_s` are max_gap_s or more apart. A stamp equal to a sample's returns that sample.
std::optional<Eigen::Isometry3d> interpolatePose(const Trajectory& trajectory, double stamp_s, double max_gap_s);

}  // namespace rivermap::eval
