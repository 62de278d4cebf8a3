#pragma once
// Ray casting against the world's boxes through a bounding volume hierarchy (binned SAH build, ordered
// traversal with early exit). The water surface is not a box: the LiDAR model intersects its plane itself.
#include <Eigen/Core>
#include <vector>

#include "shared/sim/world.hpp"

namespace rivermap::sim {

struct RayHit {
  double range_m = 0.0;
  int box = -1;                                     ///< index into the caster's boxes()
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, facing the ray
};

/// A yawed box in the form that is cheap to intersect with rays.
struct PreparedBox {
  Eigen::Vector3d center, half;
  double cos_yaw = 1.0, sin_yaw = 0.0;
  static PreparedBox of(const Box& box);
  /// Nearest entry into the box within (0, t_max] along the unit `direction`; `hit.box` is left to the caller.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max, RayHit& hit) const;
};

class RayCaster {
 public:
  /// Keeps the boxes present in pass `pass_index` (moored boats differ between passes).
  RayCaster(const std::vector<Box>& boxes, int pass_index);

  /// Nearest hit within (0, max_range_m]; `direction` must be unit length.
  bool cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m, RayHit& hit) const;
  /// Reference implementation: tests every box (used by tests and the benchmark baseline).
  bool castBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m,
                      RayHit& hit) const;

  const std::vector<Box>& boxes() const { return boxes_; }
  size_t nodeCount() const { return nodes_.size(); }

 private:
  struct Node {
    Eigen::Vector3d lower, upper;
    int first = 0;   ///< leaf: first index into order_; inner: index of the left child (right = left + 1)
    int count = 0;   ///< leaf: number of boxes (>= 0); inner: minus the index of the right child
  };
  void build(int index, int first, int count, const std::vector<Eigen::Vector3d>& lower,
             const std::vector<Eigen::Vector3d>& upper, const std::vector<Eigen::Vector3d>& centroid);
  bool intersectBox(int box, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                    RayHit& hit) const;

  std::vector<Box> boxes_;
  std::vector<PreparedBox> prepared_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace rivermap::sim
