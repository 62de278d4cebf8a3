#pragma once
// The cells of a square ring around (cx, cy) on a 2D grid: those at Chebyshev distance r (the centre cell
// for r = 0). Nearest-neighbour searches over grid buckets walk rings outwards and stop once a ring lies
// farther than the best distance found.
#include <cstdint>

namespace rivermap::mapping {

template <typename Visit>
void forEachRingCell(std::int64_t cx, std::int64_t cy, std::int64_t r, Visit&& visit) {
  if (r == 0) {
    visit(cx, cy);
    return;
  }
  for (std::int64_t d = -r; d <= r; ++d) {
    visit(cx + d, cy - r), visit(cx + d, cy + r);
    if (d != -r && d != r) visit(cx - r, cy + d), visit(cx + r, cy + d);
  }
}

}  // namespace rivermap::mapping
