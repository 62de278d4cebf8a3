#pragma once
// Nearest true surface for many points: the world's boxes on a 2D grid of their (yawed) footprints' bounding
// rectangles, searched ring by ring outwards until no unvisited cell can hold anything nearer. The demo world
// (some 4,000 boxes) answers a million map points in about a second.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shared/sim/world.hpp"

namespace rivermap::mapping {

class BoxIndex {
 public:
  /// Keeps a copy of the boxes. cell_size_m: a few metres, about the size of wall segments.
  explicit BoxIndex(std::vector<sim::Box> boxes, double cell_size_m = 2.0);

  /// Distance from p to the nearest box surface (sim::distanceToBoxSurface_m, minimum over boxes), or
  /// max_distance_m when no box surface is that near (or there are no boxes).
  double distance_m(const Eigen::Vector3d& p_map, double max_distance_m) const;
  std::size_t size() const { return boxes_.size(); }

 private:
  std::vector<sim::Box> boxes_;
  double cell_size_m_;
  std::int64_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;  ///< grid origin (in cells) and extent
  std::vector<std::uint32_t> cell_begin_;            ///< CSR: boxes of cell c are items_[cell_begin_[c] .. cell_begin_[c+1])
  std::vector<std::uint32_t> items_;
  mutable std::vector<std::uint32_t> seen_;          ///< per box: the query that last visited it (de-duplication)
  mutable std::uint32_t query_ = 0;
};

}  // namespace rivermap::mapping
