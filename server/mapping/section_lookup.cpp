#include "server/mapping/section_lookup.hpp"

#include "server/mapping/grid_ring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shared/io/section_labels_csv.hpp"

namespace rivermap::mapping {

void SectionLookup::add(const Trajectory& trajectory, const std::vector<SectionLabel>& labels) {
  if (labels.empty()) return;
  for (const auto& pose : trajectory) {
    positions_.push_back(pose.T_map_frame.translation().head<2>());
    labels_.push_back(io::labelAt(labels, pose.stamp_s));
  }
  dirty_ = true;
}

void SectionLookup::rebuild() const {
  dirty_ = false;
  if (positions_.empty()) return;
  const auto cell = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_size_m_)); };
  std::int64_t x_max = std::numeric_limits<std::int64_t>::min(), y_max = x_max;
  x0_ = y0_ = std::numeric_limits<std::int64_t>::max();
  for (const auto& p : positions_) {
    x0_ = std::min(x0_, cell(p.x())), y0_ = std::min(y0_, cell(p.y()));
    x_max = std::max(x_max, cell(p.x())), y_max = std::max(y_max, cell(p.y()));
  }
  nx_ = x_max - x0_ + 1, ny_ = y_max - y0_ + 1;
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
  const auto index = [&](const Eigen::Vector2d& p) { return static_cast<std::size_t>((cell(p.y()) - y0_) * nx_ + (cell(p.x()) - x0_)); };
  for (const auto& p : positions_) ++counts[index(p) + 1];
  for (std::size_t c = 1; c < counts.size(); ++c) counts[c] += counts[c - 1];
  cell_begin_ = counts;
  items_.assign(positions_.size(), 0);
  for (std::uint32_t i = 0; i < positions_.size(); ++i) items_[counts[index(positions_[i])]++] = i;
}

std::optional<SectionLabel> SectionLookup::labelNear(const Eigen::Vector2d& p, double max_distance_m) const {
  if (dirty_) rebuild();
  if (positions_.empty()) return std::nullopt;
  const std::int64_t cx = static_cast<std::int64_t>(std::floor(p.x() / cell_size_m_)) - x0_;
  const std::int64_t cy = static_cast<std::int64_t>(std::floor(p.y() / cell_size_m_)) - y0_;
  double best2 = max_distance_m * max_distance_m;
  std::optional<std::uint32_t> best;
  const auto visit = [&](std::int64_t x, std::int64_t y) {
    if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return;
    const auto c = static_cast<std::size_t>(y * nx_ + x);
    for (std::uint32_t k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
      const double d2 = (positions_[items_[k]] - p).squaredNorm();
      if (d2 < best2) best2 = d2, best = items_[k];
    }
  };
  const auto max_ring = static_cast<std::int64_t>(std::ceil(max_distance_m / cell_size_m_)) + 1;
  for (std::int64_t r = 0; r <= max_ring; ++r) {
    const double reach = static_cast<double>(r - 1) * cell_size_m_;
    if (r > 0 && best && best2 <= reach * reach) break;
    forEachRingCell(cx, cy, r, visit);
  }
  if (!best) return std::nullopt;
  return labels_[*best];
}

}  // namespace rivermap::mapping
