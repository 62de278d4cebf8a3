#pragma once
// The river section a map point belongs to: the section label (open sky, short / long cover, monotonous wall)
// of the trajectory pose nearest to it in map x / y. A place is labelled by where the boat was when passing
// it, so points under the expressway count as long cover even when a sweep from outside saw them.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "shared/core/section_kind.hpp"
#include "shared/core/trajectory.hpp"

namespace rivermap::mapping {

class SectionLookup {
 public:
  explicit SectionLookup(double cell_size_m = 10.0) : cell_size_m_(cell_size_m) {}

  /// Every pose of `trajectory` with the label in force at its stamp (`labels` sorted, non-empty).
  void add(const Trajectory& trajectory, const std::vector<SectionLabel>& labels);
  /// The label of the nearest pose within max_distance_m (horizontal); nullopt when there is none.
  std::optional<SectionLabel> labelNear(const Eigen::Vector2d& p_map, double max_distance_m) const;
  bool empty() const { return positions_.empty(); }

 private:
  void rebuild() const;
  double cell_size_m_;
  std::vector<Eigen::Vector2d> positions_;
  std::vector<SectionLabel> labels_;
  // Grid of pose indices, built on the first query after add().
  mutable bool dirty_ = true;
  mutable std::int64_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;
  mutable std::vector<std::uint32_t> cell_begin_, items_;
};

}  // namespace rivermap::mapping
