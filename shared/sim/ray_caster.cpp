#include "shared/sim/ray_caster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rivermap::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kLeafSize = 2;
constexpr int kBins = 16;

void boxBounds(const Box& box, Eigen::Vector3d& lower, Eigen::Vector3d& upper) {
  const double c = std::abs(std::cos(box.yaw_rad)), s = std::abs(std::sin(box.yaw_rad));
  const Eigen::Vector3d extent(c * box.half_extents_m.x() + s * box.half_extents_m.y(),
                               s * box.half_extents_m.x() + c * box.half_extents_m.y(), box.half_extents_m.z());
  lower = box.center_m - extent;
  upper = box.center_m + extent;
}

double surfaceArea(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper) {
  const Eigen::Vector3d d = (upper - lower).cwiseMax(0.0);
  return 2.0 * (d.x() * d.y() + d.y() * d.z() + d.z() * d.x());
}

// Slab test of an axis-aligned box; returns the entry distance or +inf.
inline double slabEntry(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& inv_dir, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double near = (lower[a] - origin[a]) * inv_dir[a], far = (upper[a] - origin[a]) * inv_dir[a];
    if (near > far) std::swap(near, far);
    t0 = near > t0 ? near : t0;  // NaN (0 * inf) leaves t0 unchanged
    t1 = far < t1 ? far : t1;
    if (t0 > t1) return kInf;
  }
  return t0;
}

}  // namespace

RayCaster::RayCaster(const std::vector<Box>& boxes, int pass_index) {
  const PassMask bit = PassMask{1} << pass_index;
  for (const auto& box : boxes)
    if (box.passes & bit) boxes_.push_back(box);
  for (const auto& box : boxes_)
    prepared_.push_back(PreparedBox::of(box));
  const int n = static_cast<int>(boxes_.size());
  order_.resize(static_cast<size_t>(n));
  std::vector<Eigen::Vector3d> lower(order_.size()), upper(order_.size()), centroid(order_.size());
  for (int i = 0; i < n; ++i) {
    order_[static_cast<size_t>(i)] = i;
    boxBounds(boxes_[static_cast<size_t>(i)], lower[static_cast<size_t>(i)], upper[static_cast<size_t>(i)]);
    centroid[static_cast<size_t>(i)] = 0.5 * (lower[static_cast<size_t>(i)] + upper[static_cast<size_t>(i)]);
  }
  nodes_.reserve(2 * order_.size() + 1);
  nodes_.emplace_back();
  if (n > 0) build(0, 0, n, lower, upper, centroid);
}

// Builds the subtree of order_[first, first + count) into nodes_[index]. Inner nodes keep the left child in
// `first` and the right child as `-count` (a negative count marks an inner node).
void RayCaster::build(int index, int first, int count, const std::vector<Eigen::Vector3d>& lower,
                      const std::vector<Eigen::Vector3d>& upper, const std::vector<Eigen::Vector3d>& centroid) {
  const auto at = [](auto& v, int i) -> auto& { return v[static_cast<size_t>(i)]; };
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo, clo = lo, chi = hi;
  for (int i = first; i < first + count; ++i) {
    const int b = at(order_, i);
    lo = lo.cwiseMin(at(lower, b));
    hi = hi.cwiseMax(at(upper, b));
    clo = clo.cwiseMin(at(centroid, b));
    chi = chi.cwiseMax(at(centroid, b));
  }
  at(nodes_, index).lower = lo;
  at(nodes_, index).upper = hi;
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const double extent = chi[axis] - clo[axis];
  if (count <= kLeafSize || extent <= 1e-9) {
    at(nodes_, index).first = first;
    at(nodes_, index).count = count;
    return;
  }
  // Binned surface area heuristic along the widest centroid axis.
  std::array<int, kBins> bin_count{};
  std::array<Eigen::Vector3d, kBins> bin_lo, bin_hi;
  bin_lo.fill(Eigen::Vector3d::Constant(kInf));
  bin_hi.fill(Eigen::Vector3d::Constant(-kInf));
  const auto binOf = [&](int b) {
    return std::min(kBins - 1, static_cast<int>(kBins * (at(centroid, b)[axis] - clo[axis]) / extent));
  };
  for (int i = first; i < first + count; ++i) {
    const int b = at(order_, i), k = binOf(b);
    ++at(bin_count, k);
    at(bin_lo, k) = at(bin_lo, k).cwiseMin(at(lower, b));
    at(bin_hi, k) = at(bin_hi, k).cwiseMax(at(upper, b));
  }
  double best_cost = kInf;
  int best_split = kBins / 2;
  for (int split = 1; split < kBins; ++split) {
    Eigen::Vector3d llo = Eigen::Vector3d::Constant(kInf), lhi = -llo, rlo = llo, rhi = lhi;
    int left = 0, right = 0;
    for (int k = 0; k < kBins; ++k) {
      (k < split ? left : right) += at(bin_count, k);
      (k < split ? llo : rlo) = (k < split ? llo : rlo).cwiseMin(at(bin_lo, k));
      (k < split ? lhi : rhi) = (k < split ? lhi : rhi).cwiseMax(at(bin_hi, k));
    }
    if (left == 0 || right == 0) continue;
    const double cost = left * surfaceArea(llo, lhi) + right * surfaceArea(rlo, rhi);
    if (cost < best_cost) best_cost = cost, best_split = split;
  }
  const auto begin = order_.begin() + first, end = begin + count;
  int left_count = static_cast<int>(std::partition(begin, end, [&](int b) { return binOf(b) < best_split; }) - begin);
  if (left_count == 0 || left_count == count) {  // every centroid in one bin: split by count instead
    left_count = count / 2;
    std::nth_element(begin, begin + left_count, end,
                     [&](int a, int b) { return at(centroid, a)[axis] < at(centroid, b)[axis]; });
  }
  const int left_index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  build(left_index, first, left_count, lower, upper, centroid);
  const int right_index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  build(right_index, first + left_count, count - left_count, lower, upper, centroid);
  at(nodes_, index).first = left_index;
  at(nodes_, index).count = -right_index;
}

PreparedBox PreparedBox::of(const Box& box) {
  return {box.center_m, box.half_extents_m, std::cos(box.yaw_rad), std::sin(box.yaw_rad)};
}

bool PreparedBox::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                            RayHit& hit) const {
  const Eigen::Vector3d d = origin - center;
  // Into the box frame (rotation by -yaw about z).
  const Eigen::Vector3d o(cos_yaw * d.x() + sin_yaw * d.y(), -sin_yaw * d.x() + cos_yaw * d.y(), d.z());
  const Eigen::Vector3d v(cos_yaw * direction.x() + sin_yaw * direction.y(),
                          -sin_yaw * direction.x() + cos_yaw * direction.y(), direction.z());
  double t0 = 0.0, t1 = t_max;
  int entry_axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(v[a]) < 1e-12) {
      if (std::abs(o[a]) > half[a]) return false;
      continue;
    }
    const double inv = 1.0 / v[a];
    double near = (-half[a] - o[a]) * inv, far = (half[a] - o[a]) * inv;
    if (near > far) std::swap(near, far);
    if (near > t0) t0 = near, entry_axis = a;
    if (far < t1) t1 = far;
    if (t0 > t1) return false;
  }
  if (entry_axis < 0 || t0 <= 0.0) return false;  // origin inside the box: no surface ahead to report
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
  n_local[entry_axis] = v[entry_axis] > 0.0 ? -1.0 : 1.0;
  hit.range_m = t0;
  hit.normal = Eigen::Vector3d(cos_yaw * n_local.x() - sin_yaw * n_local.y(),
                               sin_yaw * n_local.x() + cos_yaw * n_local.y(), n_local.z());
  return true;
}

bool RayCaster::intersectBox(int b, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                             RayHit& hit) const {
  if (!prepared_[static_cast<size_t>(b)].intersect(origin, direction, t_max, hit)) return false;
  hit.box = b;
  return true;
}

bool RayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m,
                     RayHit& hit) const {
  if (order_.empty()) return false;
  const Eigen::Vector3d inv_dir = direction.cwiseInverse();
  double best = max_range_m;
  bool found = false;
  std::array<int, 64> stack;
  int top = 0;
  if (slabEntry(nodes_[0].lower, nodes_[0].upper, origin, inv_dir, best) == kInf) return false;
  stack[static_cast<size_t>(top++)] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<size_t>(stack[static_cast<size_t>(--top)])];
    if (node.count >= 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        RayHit candidate;
        if (intersectBox(order_[static_cast<size_t>(i)], origin, direction, best, candidate)) {
          best = candidate.range_m;
          hit = candidate;
          found = true;
        }
      }
      continue;
    }
    const int left = node.first, right = -node.count;
    const double t_left = slabEntry(nodes_[static_cast<size_t>(left)].lower, nodes_[static_cast<size_t>(left)].upper, origin, inv_dir, best);
    const double t_right = slabEntry(nodes_[static_cast<size_t>(right)].lower, nodes_[static_cast<size_t>(right)].upper, origin, inv_dir, best);
    // Push the far child first so the near one is visited first and shrinks `best` early.
    if (t_left <= t_right) {
      if (t_right != kInf) stack[static_cast<size_t>(top++)] = right;
      if (t_left != kInf) stack[static_cast<size_t>(top++)] = left;
    } else {
      if (t_left != kInf) stack[static_cast<size_t>(top++)] = left;
      if (t_right != kInf) stack[static_cast<size_t>(top++)] = right;
    }
  }
  return found;
}

bool RayCaster::castBruteForce(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range_m,
                               RayHit& hit) const {
  double best = max_range_m;
  bool found = false;
  for (int b = 0; b < static_cast<int>(prepared_.size()); ++b) {
    RayHit candidate;
    if (intersectBox(b, origin, direction, best, candidate)) {
      best = candidate.range_m;
      hit = candidate;
      found = true;
    }
  }
  return found;
}

}  // namespace rivermap::sim
