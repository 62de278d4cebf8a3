#pragma once
// The local map that scans are matched against: a voxel hash of recent points in the odometry (or map)
// frame, a few points per voxel (a full voxel replaces its oldest point), forgetting voxels far from the boat. Each voxel keeps a plane normal for
// point-to-plane matching, refreshed when its points change.
#include <Eigen/Core>
#include <unordered_map>
#include <vector>

#include "shared/registration/point_map.hpp"
#include "shared/registration/voxel_key.hpp"

namespace rivermap::registration {

struct LocalMapConfig {
  double voxel_size_m = 1.0;
  int max_points_per_voxel = 20;
  double min_point_spacing_m = 0.1;  ///< a new point closer than this to a voxel's points is not stored
  double max_distance_m = 120.0;     ///< voxels farther from the boat are dropped
};

class LocalMap final : public PointMap {
 public:
  explicit LocalMap(const LocalMapConfig& config);

  void insert(const std::vector<Eigen::Vector3d>& points_in_map);
  void removeFarFrom(const Eigen::Vector3d& position_m);
  /// Nearest stored point among the 8 voxels around `query` (complete within half a voxel); false when none.
  bool nearest(const Eigen::Vector3d& query, MapNeighbor& neighbor) const override;

  bool empty() const override { return voxels_.empty(); }
  std::size_t pointCount() const;
  std::size_t voxelCount() const { return voxels_.size(); }
  void clear() { voxels_.clear(); }

 private:
  struct Voxel {
    std::vector<Eigen::Vector3d> points;
    std::size_t oldest = 0;  ///< where the next point goes once the voxel is full
    bool dirty = false;      ///< changed by the insert in progress
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  };
  static void refreshNormal(Voxel& voxel);

  LocalMapConfig config_;
  double inverse_size_;
  std::unordered_map<VoxelKey, Voxel, VoxelKeyHash> voxels_;
  std::vector<Voxel*> touched_;  ///< reused across inserts
};

}  // namespace rivermap::registration
