#pragma once
// What ICP matches against: any map that answers "nearest stored point (and its plane normal) to here".
// The onboard local map and the shore's tiled base map both implement it, so one ICP serves both.
#include <Eigen/Core>

namespace rivermap::registration {

struct MapNeighbor {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit; zero where the map is not planar enough
  double distance_m = 0.0;
};

class PointMap {
 public:
  virtual ~PointMap() = default;
  /// Nearest stored point to `query` (map frame) within the map's search radius; false when there is none.
  virtual bool nearest(const Eigen::Vector3d& query, MapNeighbor& neighbor) const = 0;
  virtual bool empty() const = 0;
};

}  // namespace rivermap::registration
