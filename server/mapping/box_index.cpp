#include "server/mapping/box_index.hpp"

#include "server/mapping/grid_ring.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::mapping {

namespace {

struct Rect {
  double x_min, y_min, x_max, y_max;
};

Rect footprint(const sim::Box& b) {
  const double c = std::abs(std::cos(b.yaw_rad)), s = std::abs(std::sin(b.yaw_rad));
  const double hx = c * b.half_extents_m.x() + s * b.half_extents_m.y();
  const double hy = s * b.half_extents_m.x() + c * b.half_extents_m.y();
  return {b.center_m.x() - hx, b.center_m.y() - hy, b.center_m.x() + hx, b.center_m.y() + hy};
}

}  // namespace

BoxIndex::BoxIndex(std::vector<sim::Box> boxes, double cell_size_m)
    : boxes_(std::move(boxes)), cell_size_m_(cell_size_m), seen_(boxes_.size(), 0) {
  if (boxes_.empty()) return;
  std::vector<Rect> rects;
  Rect all{1e300, 1e300, -1e300, -1e300};
  for (const auto& b : boxes_) {
    rects.push_back(footprint(b));
    all = {std::min(all.x_min, rects.back().x_min), std::min(all.y_min, rects.back().y_min),
           std::max(all.x_max, rects.back().x_max), std::max(all.y_max, rects.back().y_max)};
  }
  const auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_size_m_)); };
  x0_ = cell(all.x_min), y0_ = cell(all.y_min);
  nx_ = cell(all.x_max) - x0_ + 1, ny_ = cell(all.y_max) - y0_ + 1;
  // Two passes (count, fill) into one flat array.
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  const auto each_cell = [&](const Rect& r, auto&& visit) {
    for (std::int64_t y = cell(r.y_min) - y0_; y <= cell(r.y_max) - y0_; ++y)
      for (std::int64_t x = cell(r.x_min) - x0_; x <= cell(r.x_max) - x0_; ++x) visit(static_cast<std::size_t>(y * nx_ + x));
  };
  for (const auto& r : rects) each_cell(r, [&](std::size_t c) { ++counts[c + 1]; });
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  cell_begin_ = counts;
  items_.resize(counts.back());
  for (std::uint32_t i = 0; i < rects.size(); ++i) each_cell(rects[i], [&](std::size_t c) { items_[counts[c]++] = i; });
}

double BoxIndex::distance_m(const Eigen::Vector3d& p, double max_distance_m) const {
  if (boxes_.empty()) return max_distance_m;
  if (++query_ == 0) std::fill(seen_.begin(), seen_.end(), 0), query_ = 1;
  const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x() / cell_size_m_)) - x0_;
  const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y() / cell_size_m_)) - y0_;
  double best = max_distance_m;
  const auto visit = [&](std::int64_t x, std::int64_t y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
    const auto c = static_cast<std::size_t>(y * nx_ + x);
    for (std::uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
      const std::uint32_t i = items_[k];
      if (seen_[i] == query_) continue;
      seen_[i] = query_;
      best = std::min(best, sim::distanceToBoxSurface_m(boxes_[i], p));
    }
  };
  // Ring r holds the cells at Chebyshev distance r; anything outside rings 0..r is at least r cells away.
  const auto max_ring = static_cast<std::int64_t>(std::ceil(max_distance_m / cell_size_m_)) + 1;
  for (std::int64_t r = 0; r <= max_ring; ++r) {
    if (r > 0 && best <= static_cast<double>(r - 1) * cell_size_m_) break;
    forEachRingCell(cx, cy, r, visit);
  }
  return best;
}

}  // namespace rivermap::mapping
