#include "client/odometry/scan_preprocessor.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::odometry {

namespace {

constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

std::uint64_t packVoxel(const Eigen::Vector3d& p, double inverse_size) {
  // 21 bits per axis (+-1e6 voxels) is far more than a sensor's range needs.
  const auto axis = [&](double v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse_size)) + (1 << 20)) & 0x1FFFFF;
  };
  return axis(p.x()) | (axis(p.y()) << 21) | (axis(p.z()) << 42);
}

std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  return x ^ (x >> 33);
}

}  // namespace

ScanPreprocessor::ScanPreprocessor(const PreprocessConfig& config)
    : config_(config), sample_state_(config.sampling_seed ? config.sampling_seed : 1) {}

PreprocessStats ScanPreprocessor::process(const io::LidarCloud& cloud, const Eigen::Isometry3d& motion_over_sweep,
                                          double sweep_duration_s, std::vector<Eigen::Vector3d>& deskewed,
                                          std::vector<Eigen::Vector3d>& sampled) {
  PreprocessStats stats;
  stats.input = cloud.size();
  deskewed.clear();
  sampled.clear();
  // Deskew (constant velocity over the sweep): a point fired at time t moves by the fraction t / T of the
  // sweep's motion, as a rotation vector and a translation scaled by that fraction.
  const Eigen::AngleAxisd rotation(motion_over_sweep.rotation());
  const Eigen::Vector3d rotation_vector = rotation.angle() * rotation.axis();
  const Eigen::Vector3d translation = motion_over_sweep.translation();
  const bool deskew = config_.deskew && sweep_duration_s > 0.0 &&
                      (rotation.angle() > 1e-9 || translation.squaredNorm() > 1e-12);
  const double min_r2 = config_.min_range_m * config_.min_range_m, max_r2 = config_.max_range_m * config_.max_range_m;
  for (const auto& point : cloud) {
    const Eigen::Vector3d p(point.x, point.y, point.z);
    const double r2 = p.squaredNorm();
    if (!std::isfinite(r2) || r2 < min_r2 || r2 > max_r2) continue;  // NaN, inf, zero range, boat, far
    if (!deskew) {
      deskewed.push_back(p);
      continue;
    }
    const double u = std::clamp(static_cast<double>(point.t) / sweep_duration_s, 0.0, 1.0);
    const Eigen::Vector3d w = u * rotation_vector;
    const double angle = w.norm();
    const Eigen::Vector3d rotated = angle > 1e-12 ? Eigen::AngleAxisd(angle, w / angle) * p : p;
    deskewed.push_back(rotated + u * translation);
  }
  stats.valid = deskewed.size();

  if (config_.use_height_band) {
    in_band_.clear();
    for (const auto& p : deskewed)
      if (p.z() >= config_.band_min_m && p.z() <= config_.band_max_m) in_band_.push_back(p);
  }
  const std::vector<Eigen::Vector3d>& band = config_.use_height_band ? in_band_ : deskewed;
  stats.in_band = band.size();
  stats.voxels = voxelRepresentatives(band, config_.voxel_size_m, representatives_);
  stats.representatives = representatives_.size();
  voxelRepresentatives(band, config_.map_voxel_size_m, map_points_);

  // Uniform sampling down to the budget: a random subset, the same size wherever the points are.
  const std::size_t budget = static_cast<std::size_t>(std::max(0, config_.max_sampled_points));
  if (representatives_.size() <= budget) {
    sampled = representatives_;
  } else {
    // A random subset: partial Fisher-Yates over indices (the representatives keep their order).
    order_.resize(representatives_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::uint32_t>(i);
    for (std::size_t i = 0; i < budget; ++i) {
      sample_state_ ^= sample_state_ << 13;
      sample_state_ ^= sample_state_ >> 7;
      sample_state_ ^= sample_state_ << 17;
      const std::size_t j = i + static_cast<std::size_t>(sample_state_ % (order_.size() - i));
      std::swap(order_[i], order_[j]);
      sampled.push_back(representatives_[order_[i]]);
    }
  }
  stats.sampled = sampled.size();
  return stats;
}

// The first point of each voxel that collects at least k points; returns the number of voxels.
std::size_t ScanPreprocessor::voxelRepresentatives(const std::vector<Eigen::Vector3d>& points, double voxel_size_m,
                                                   std::vector<Eigen::Vector3d>& out) {
  const std::size_t wanted = std::size_t{1} << static_cast<int>(std::ceil(std::log2(2.0 * static_cast<double>(points.size()) + 1.0)));
  if (slot_key_.size() < std::max<std::size_t>(1024, wanted)) {
    slot_key_.assign(std::max<std::size_t>(1024, wanted), kEmpty);
    slot_point_.assign(slot_key_.size(), -1);
    slot_count_.assign(slot_key_.size(), 0);
  }
  const std::size_t mask = slot_key_.size() - 1;
  const double inverse = 1.0 / voxel_size_m;
  used_slots_.clear();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint64_t key = packVoxel(points[i], inverse);
    std::size_t slot = mix(key) & mask;
    while (slot_key_[slot] != kEmpty && slot_key_[slot] != key) slot = (slot + 1) & mask;
    if (slot_key_[slot] == kEmpty) {
      slot_key_[slot] = key;
      slot_point_[slot] = static_cast<std::int32_t>(i);
      slot_count_[slot] = 0;
      used_slots_.push_back(static_cast<std::uint32_t>(slot));
    }
    ++slot_count_[slot];
  }
  out.clear();
  for (const std::uint32_t slot : used_slots_) {
    if (slot_count_[slot] >= config_.min_points_per_voxel) out.push_back(points[static_cast<std::size_t>(slot_point_[slot])]);
    slot_key_[slot] = kEmpty;  // leave the table empty for the next call
  }
  return used_slots_.size();
}

}  // namespace rivermap::odometry
