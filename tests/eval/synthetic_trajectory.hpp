#pragma once
// Ground truth the tests can reason about exactly: a boat on a circular arc of 200 m radius (turning left),
// 2.5 m/s, 10 Hz, heading along the arc, at a realistic epoch so time arithmetic is tested at full magnitude.
#include <cmath>
#include <functional>

#include "shared/core/trajectory.hpp"

namespace rivermap::eval::test {

constexpr double kStart_s = 1.7e9;
constexpr double kRate_hz = 10.0;
constexpr double kSpeed_mps = 2.5;
constexpr double kRadius_m = 200.0;

inline double stampOf(int index) { return kStart_s + index / kRate_hz; }
inline double pathLengthOf(int index) { return index * kSpeed_mps / kRate_hz; }

inline Eigen::Isometry3d arcPose(double path_length_m) {
  const double angle = path_length_m / kRadius_m;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(kRadius_m * std::sin(angle), kRadius_m * (1.0 - std::cos(angle)), 0.0);
  return pose;
}

/// `count` poses: 1000 is 100 s and 250 m of path.
inline Trajectory arcTrajectory(int count = 1000) {
  Trajectory trajectory;
  for (int k = 0; k < count; ++k) trajectory.push_back({stampOf(k), arcPose(pathLengthOf(k))});
  return trajectory;
}

/// A copy of `trajectory` with pose k replaced by perturb(k, pose).
inline Trajectory perturbed(const Trajectory& trajectory,
                            const std::function<Eigen::Isometry3d(int, const Eigen::Isometry3d&)>& perturb) {
  Trajectory result = trajectory;
  for (std::size_t k = 0; k < result.size(); ++k)
    result[k].T_map_frame = perturb(static_cast<int>(k), result[k].T_map_frame);
  return result;
}

}  // namespace rivermap::eval::test
