#include "server/relocalization/scan_selection.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::relocalization {

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Matrix3d levellingOf(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(-yawOf(R), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
}

namespace {

// Spreads the low 16 bits of v to the even bits (Morton interleaving).
std::uint32_t spreadBits(std::uint32_t v) {
  v &= 0xFFFF;
  v = (v | (v << 8)) & 0x00FF00FFu;
  v = (v | (v << 4)) & 0x0F0F0F0Fu;
  v = (v | (v << 2)) & 0x33333333u;
  return (v | (v << 1)) & 0x55555555u;
}

}  // namespace

// The fine points in Z order of their 1 m x, y cells: consecutive nearest-point queries then read the same
// map voxels, which stay in the cache (a shuffled order made every query a cache miss on tiles of megabytes).
void ScanSelector::sortForLocality(std::vector<Eigen::Vector3d>& points) {
  morton_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto cell = [](double v) { return static_cast<std::uint32_t>(static_cast<std::int64_t>(std::floor(v)) + (1 << 15)); };
    const std::uint64_t code = spreadBits(cell(points[i].x())) | (std::uint64_t{spreadBits(cell(points[i].y()))} << 1);
    morton_.push_back({code, static_cast<std::uint32_t>(i)});
  }
  std::sort(morton_.begin(), morton_.end());
  sorted_.clear();
  for (const auto& entry : morton_) sorted_.push_back(points[entry.second]);
  points.swap(sorted_);
}

ScanSelectionCounts ScanSelector::select(const std::vector<Eigen::Vector3d>& scan, const Eigen::Isometry3d& prior,
                                         double band_min_z_m, double band_max_z_m) {
  ScanSelectionCounts counts;
  counts.input = scan.size();
  valid_.clear();
  band_.clear();
  level_xy_.clear();
  fine_.clear();
  const double min2 = config_.min_range_m * config_.min_range_m, max2 = config_.max_range_m * config_.max_range_m;
  const double z_lo = band_min_z_m - config_.band_margin_m, z_hi = band_max_z_m + config_.band_margin_m;
  const Eigen::Matrix3d R = prior.linear(), level = levellingOf(R);
  const double z0 = prior.translation().z();
  double max_r2 = 0.0;
  for (const auto& p : scan) {
    if (!p.allFinite()) {
      ++counts.invalid;
      continue;
    }
    const double r2 = p.squaredNorm();
    if (r2 < min2 || r2 > max2) {
      ++counts.out_of_range;
      continue;
    }
    valid_.push_back(p);
    max_r2 = std::max(max_r2, r2);
    const double z = R.row(2).dot(p) + z0;
    if (z < z_lo || z > z_hi) continue;
    band_.push_back(p);
    level_xy_.push_back((level * p).head<2>());
  }
  counts.valid = valid_.size();
  counts.band = band_.size();
  counts.max_range_m = std::sqrt(max_r2);

  // One point per fine voxel: sort indices by voxel key (then input order, so the choice is repeatable).
  const double inverse = 1.0 / config_.fine_voxel_m;
  const auto axis = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse)) + (1 << 20)) & 0x1FFFFF;
  };
  keys_.clear();
  for (const auto& p : band_) keys_.push_back(axis(p.x()) | (axis(p.y()) << 21) | (axis(p.z()) << 42));
  order_.resize(band_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
  std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return keys_[a] != keys_[b] ? keys_[a] < keys_[b] : a < b; });
  for (std::size_t i = 0; i < order_.size(); ++i)
    if (i == 0 || keys_[order_[i]] != keys_[order_[i - 1]]) fine_.push_back(band_[order_[i]]);
  if (fine_.size() > config_.max_fine_points) {
    std::uint64_t state = 0xD1B54A32D192ED03ull;
    for (std::size_t i = 0; i < config_.max_fine_points; ++i) {  // partial Fisher-Yates
      state ^= state << 13, state ^= state >> 7, state ^= state << 17;
      std::swap(fine_[i], fine_[i + state % (fine_.size() - i)]);
    }
    fine_.resize(config_.max_fine_points);
  }
  sortForLocality(fine_);
  counts.fine = fine_.size();
  return counts;
}

}  // namespace rivermap::relocalization
