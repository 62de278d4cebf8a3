#pragma once
// A trajectory: poses of one frame in the map frame, ordered by time.
#include <Eigen/Geometry>
#include <vector>

namespace rivermap {

struct StampedPose {
  double stamp_s = 0.0;                                       ///< UTC seconds since the Unix epoch
  Eigen::Isometry3d T_map_frame = Eigen::Isometry3d::Identity();  ///< pose of the frame in the map frame
};

using Trajectory = std::vector<StampedPose>;

}  // namespace rivermap
