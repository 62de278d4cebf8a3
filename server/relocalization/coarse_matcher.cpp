#include "server/relocalization/coarse_matcher.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::relocalization {

namespace {

std::int64_t cellOf(double v_m, double resolution_m) { return static_cast<std::int64_t>(std::floor(v_m / resolution_m)); }

}  // namespace

// One point per grid cell (in the levelled sensor frame) so that near and far surfaces weigh by their
// length, not by their point density; a deterministic uniform subsample beyond the budget.
void CoarseMatcher::decimate(const std::vector<Eigen::Vector2d>& points, double resolution_m) {
  points_.clear();
  cell_keys_.clear();
  const double max_r2 = config_.max_range_m * config_.max_range_m;
  for (const auto& p : points) {
    if (p.squaredNorm() > max_r2) continue;
    const std::int64_t key = (cellOf(p.x(), resolution_m) << 32) ^ (cellOf(p.y(), resolution_m) & 0xFFFFFFFF);
    cell_keys_.push_back(key);
    points_.push_back(p);
  }
  // Keep the first point of each cell: sort indices by key (stable), take run heads.
  auto& order = order_;
  order.resize(points_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {  // by cell, then input order
    return cell_keys_[a] != cell_keys_[b] ? cell_keys_[a] < cell_keys_[b] : a < b;
  });
  auto& kept = kept_;
  kept.clear();
  for (std::size_t i = 0; i < order.size(); ++i)
    if (i == 0 || cell_keys_[order[i]] != cell_keys_[order[i - 1]]) kept.push_back(points_[order[i]]);
  if (kept.size() > config_.max_points) {
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    for (std::size_t i = 0; i < config_.max_points; ++i) {  // partial Fisher-Yates
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;
      std::swap(kept[i], kept[i + state % (kept.size() - i)]);
    }
    kept.resize(config_.max_points);
  }
  points_.swap(kept);
}

void CoarseMatcher::prepareYaws(const CoarseWindow& window, double resolution_m) {
  double max_range = 1.0;
  for (const auto& p : points_) max_range = std::max(max_range, p.norm());
  // The yaw step that moves the farthest point by yaw_step_cells cells.
  const double arc = config_.yaw_step_cells * resolution_m;
  const double step = std::acos(std::clamp(1.0 - arc * arc / (2.0 * max_range * max_range), -1.0, 1.0));
  const int half_steps = static_cast<int>(std::ceil(window.half_width.z() / step));
  yaws_.clear();
  for (int j = -half_steps; j <= half_steps; ++j) yaws_.push_back(window.center.z() + j * step);
  resolution_m_ = resolution_m;
  origin_x_m_ = window.center.x() - window.half_width.x();
  origin_y_m_ = window.center.y() - window.half_width.y();
  offsets_x_ = static_cast<std::int32_t>(std::floor(2.0 * window.half_width.x() / resolution_m)) + 1;
  offsets_y_ = static_cast<std::int32_t>(std::floor(2.0 * window.half_width.y() / resolution_m)) + 1;
  if (yaw_cells_.size() < yaws_.size()) yaw_cells_.resize(yaws_.size());
  for (std::size_t j = 0; j < yaws_.size(); ++j) {
    const double c = std::cos(yaws_[j]), s = std::sin(yaws_[j]);
    auto& cells = yaw_cells_[j];
    cells.clear();
    for (const auto& p : points_)
      cells.push_back({cellOf(c * p.x() - s * p.y() + origin_x_m_, resolution_m), cellOf(s * p.x() + c * p.y() + origin_y_m_, resolution_m)});
  }
}

// A node is excluded when its whole block of offsets lies within the neighbourhood of an excluded peak.
bool CoarseMatcher::excluded(const Node& node) const {
  const double size = static_cast<double>((std::int64_t{1} << node.level) - 1);
  for (const Exclusion& e : exclusions_)
    if (std::abs(node.yaw - e.yaw) <= exclusion_yaw_steps_ && node.ox >= e.x - exclusion_cells_ &&
        node.ox + size <= e.x + exclusion_cells_ && node.oy >= e.y - exclusion_cells_ && node.oy + size <= e.y + exclusion_cells_)
      return true;
  return false;
}

void CoarseMatcher::descend(const TileSet& map, const Node& node, Node& best) {
  if (node.level == 0) {
    if (node.score > best.score && !excluded(node)) best = node;
    return;
  }
  auto& children = children_[static_cast<std::size_t>(node.level - 1)];
  children.clear();
  const std::int32_t half = std::int32_t{1} << (node.level - 1);
  for (std::int32_t dy : {0, half})
    for (std::int32_t dx : {0, half}) {
      Node child{node.yaw, node.ox + dx, node.oy + dy, node.level - 1, 0};
      if (child.ox >= offsets_x_ || child.oy >= offsets_y_ || excluded(child)) continue;
      child.score = map.score(child.level, yaw_cells_[static_cast<std::size_t>(child.yaw)], child.ox, child.oy);
      ++stats_.nodes_scored;
      if (child.score > best.score) children.push_back(child);
    }
  std::sort(children.begin(), children.end(), [](const Node& a, const Node& b) { return a.score > b.score; });
  // children_[level - 1] belongs to this call: the recursion below fills the buffers of lower levels only.
  for (const Node& child : children) {
    if (child.score <= best.score) break;  // sorted: no later child can beat the best either
    descend(map, child, best);
  }
}

CoarseMatcher::Node CoarseMatcher::runSearch(const TileSet& map, std::int64_t min_score) {
  roots_.clear();
  const std::int32_t step = std::int32_t{1} << top_level_;
  for (std::int32_t j = 0; j < static_cast<std::int32_t>(yaws_.size()); ++j)
    for (std::int32_t oy = 0; oy < offsets_y_; oy += step)
      for (std::int32_t ox = 0; ox < offsets_x_; ox += step) {
        Node root{j, ox, oy, top_level_, 0};
        if (excluded(root)) continue;
        root.score = map.score(top_level_, yaw_cells_[static_cast<std::size_t>(j)], ox, oy);
        ++stats_.nodes_scored;
        if (root.score > min_score) roots_.push_back(root);
      }
  std::sort(roots_.begin(), roots_.end(), [](const Node& a, const Node& b) { return a.score > b.score; });
  Node best{-1, 0, 0, 0, min_score};
  for (const Node& root : roots_) {
    if (root.score <= best.score) break;
    descend(map, root, best);
  }
  return best;
}

CoarsePeak CoarseMatcher::peakOf(const Node& n) const {
  CoarsePeak peak;
  if (n.yaw < 0) return peak;
  peak.found = true;
  peak.pose = Eigen::Vector3d(origin_x_m_ + n.ox * resolution_m_, origin_y_m_ + n.oy * resolution_m_, yaws_[static_cast<std::size_t>(n.yaw)]);
  peak.score = static_cast<double>(n.score) / (255.0 * static_cast<double>(points_.size()));
  return peak;
}

CoarsePeak CoarseMatcher::search(const std::vector<Eigen::Vector2d>& points_level, const CoarseWindow& window, const TileSet& map) {
  stats_ = CoarseStats{};
  exclusions_.clear();
  points_.clear();
  yaws_.clear();
  if (!map.hasGrid()) return {};
  decimate(points_level, map.gridResolution_m());
  stats_.points = points_.size();
  if (points_.empty()) return {};
  prepareYaws(window, map.gridResolution_m());
  stats_.yaw_steps = yaws_.size();
  stats_.angular_step_rad = yaws_.size() > 1 ? yaws_[1] - yaws_[0] : 0.0;
  // The top level: the smallest window that covers all offsets in one root per yaw, within the pyramid.
  top_level_ = 0;
  while (top_level_ + 1 < map.gridLevels() && (std::int32_t{1} << top_level_) < std::max(offsets_x_, offsets_y_)) ++top_level_;
  children_.resize(static_cast<std::size_t>(top_level_) + 1);
  exclusion_cells_ = config_.distinct_distance_m / resolution_m_;
  exclusion_yaw_steps_ = stats_.angular_step_rad > 0 ? config_.distinct_angle_rad / stats_.angular_step_rad : 0.0;
  const double full = 255.0 * static_cast<double>(points_.size());
  return peakOf(runSearch(map, static_cast<std::int64_t>(config_.min_score * full)));
}

CoarsePeak CoarseMatcher::distinctPeak(const std::vector<Eigen::Vector3d>& excluded, double floor, const TileSet& map) {
  if (points_.empty() || yaws_.empty()) return {};
  exclusions_.clear();
  const double step = stats_.angular_step_rad > 0 ? stats_.angular_step_rad : 1.0;
  for (const auto& pose : excluded)
    exclusions_.push_back({(pose.z() - yaws_.front()) / step, (pose.x() - origin_x_m_) / resolution_m_, (pose.y() - origin_y_m_) / resolution_m_});
  const double full = 255.0 * static_cast<double>(points_.size());
  return peakOf(runSearch(map, static_cast<std::int64_t>(std::max(floor, config_.min_score) * full)));
}

double CoarseMatcher::scoreAt(const std::vector<Eigen::Vector2d>& points_level, const Eigen::Vector3d& pose, const TileSet& map) {
  if (!map.hasGrid() || points_level.empty()) return 0.0;
  const double c = std::cos(pose.z()), s = std::sin(pose.z()), r = map.gridResolution_m();
  std::int64_t sum = 0;
  for (const auto& p : points_level)
    sum += map.likelihood(0, cellOf(c * p.x() - s * p.y() + pose.x(), r), cellOf(s * p.x() + c * p.y() + pose.y(), r));
  return static_cast<double>(sum) / (255.0 * static_cast<double>(points_level.size()));
}

}  // namespace rivermap::relocalization
