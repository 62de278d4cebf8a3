#pragma once
// The fine-registration search structure of one static map tile: a voxel hash on a grid shared by every
// tile (voxel (i, j, k) spans [i, i+1) * size on each axis from the map origin); per voxel the points with
// their own plane normal (fitted once at load from the tile's full-density points), planar ones thinned. Queries take a
// global voxel key, so the nearest point across a tile border is the closer of the two tiles' answers.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shared/registration/point_map.hpp"

namespace rivermap::map_store {

struct PointIndexConfig {
  double voxel_size_m = 1.0;       ///< search cell; a query (2x2x2 cells) is complete within half of it
  double point_spacing_m = 0.10;   ///< planar points: one per sub-cell of this size (the map voxel: all kept)
  double normal_radius_m = 0.5;    ///< neighbourhood of the plane fit
  int min_normal_neighbors = 6;    ///< fewer neighbours: no normal (point-to-point there)
  double max_thickness_m = 0.07;   ///< planar: sigma along the normal at most this (3 cm range noise)...
  double min_spread_m = 0.10;      ///< ...and at least this along the second direction
};

/// Packs a global voxel index (21 bits per axis, +-1e6 voxels) into one key; also used by the tile set.
std::uint64_t packVoxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz);

class TilePointIndex {
 public:
  TilePointIndex() = default;
  TilePointIndex(const std::vector<Eigen::Vector3f>& points_map, const PointIndexConfig& config);

  /// Nearest stored point to `query` in the voxel `key` (a global key, packVoxelKey) if it is closer than
  /// sqrt(best_d2); then updates best_d2 and `neighbor` (distance_m is left to the caller) and returns true.
  bool nearestInVoxel(const Eigen::Vector3f& query, std::uint64_t key, float& best_d2, registration::MapNeighbor& neighbor) const;

  std::size_t pointCount() const { return points_.size(); }       ///< stored (after spacing)
  std::size_t planarCount() const { return planar_; }              ///< stored points with a normal
  std::size_t voxelCount() const { return voxel_count_; }
  std::size_t memoryBytes() const;
  double voxelSize_m() const { return voxel_size_m_; }

 private:
  std::size_t slotOf(std::uint64_t key) const;

  double voxel_size_m_ = 1.0;
  // Open addressing: keys_[slot] (kEmptyKey when free) -> points_[begin_[slot], begin_[slot] + count_[slot]).
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> begin_;
  std::vector<std::uint16_t> count_;
  std::size_t mask_ = 0, voxel_count_ = 0, planar_ = 0;
  std::vector<Eigen::Vector3f> points_, normals_;  ///< grouped by voxel; zero normal where not planar
};

}  // namespace rivermap::map_store
