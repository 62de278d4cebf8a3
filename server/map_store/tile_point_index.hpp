#pragma once
// The fine-registration search structure of one static map tile: a voxel hash on a grid shared by every
// tile (voxel (i, j, k) spans [i, i+1) * size on each axis from the map origin); per voxel the points with
// their own plane normal (fitted once from the tile's full-density points), planar ones thinned, ordered by
// the voxel's octants so that a query reads its own octant first and skips every one farther than the best
// point so far (a voxel of a wall holds some 100 points; a query reads some 40). The voxels sit in a
// column-compressed grid over the tile (per x, y column the z range it occupies): a lookup is two reads, no
// hash. Queries take global voxel indices, so the nearest point across a tile border is the closer of the
// two tiles' answers.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "shared/registration/point_map.hpp"

namespace rivermap::map_store {
class BinaryWriter;
class BinaryReader;
}  // namespace rivermap::map_store

namespace rivermap::map_store {

struct PointIndexConfig {
  double voxel_size_m = 1.0;       ///< search cell; a query (2x2x2 cells) is complete within half of it
  double point_spacing_m = 0.10;   ///< planar points: one per sub-cell of this size (the map voxel: all kept)
  double normal_radius_m = 0.5;    ///< neighbourhood of the plane fit
  int min_normal_neighbors = 6;    ///< fewer neighbours: no normal (point-to-point there)
  double max_thickness_m = 0.07;   ///< planar: sigma along the normal at most this (3 cm range noise)...
  double min_spread_m = 0.10;      ///< ...and at least this along the second direction
  bool octants = true;             ///< order each voxel's points by octant, for the query's pruning (false: the bench's baseline)
};

/// Packs a global voxel index (21 bits per axis, +-1e6 voxels) into one key; also used by the tile set.
std::uint64_t packVoxelKey(std::int64_t ix, std::int64_t iy, std::int64_t iz);

class TilePointIndex {
 public:
  TilePointIndex() = default;
  TilePointIndex(const std::vector<Eigen::Vector3f>& points_map, const PointIndexConfig& config);

  /// The index as stored with a tile (tile_search_file), and back; read() checks every offset against the
  /// arrays it points into and throws InputError naming the field (never an index out of range later).
  void write(BinaryWriter& out) const;
  static TilePointIndex read(BinaryReader& in);

  /// Nearest stored point to `query` in the global voxel `voxel` (i, j, k) if it is closer than
  /// sqrt(best_d2); then updates best_d2 and `neighbor` (distance_m is left to the caller) and returns true.
  bool nearestInVoxel(const Eigen::Vector3f& query, const std::int64_t voxel[3], float& best_d2,
                      registration::MapNeighbor& neighbor) const;

  std::size_t pointCount() const { return points_.size(); }       ///< stored (after spacing)
  const Eigen::Vector3f& point(std::size_t i) const { return points_[i]; }  ///< i < pointCount()
  std::size_t planarCount() const { return planar_; }              ///< stored points with a normal
  std::size_t voxelCount() const { return voxel_count_; }
  std::size_t memoryBytes() const;
  double voxelSize_m() const { return voxel_size_m_; }

 private:
  struct Column {
    std::int32_t z0 = 0;           ///< lowest voxel z of the column
    std::uint32_t depth = 0;       ///< voxels from z0 up (0: an empty column)
    std::uint32_t first_cell = 0;  ///< the column's first entry in cells_
  };
  /// One voxel: points_[first_point + (o ? octant_end[o - 1] : 0), first_point + octant_end[o]) lie in octant
  /// o (bit 0: the upper half in x, bit 1: y, bit 2: z); all zero when the voxel is empty.
  struct Cell {
    std::uint32_t first_point = 0;
    std::uint16_t octant_end[8] = {};
  };
  void groupByVoxel(const std::vector<Eigen::Vector3f>& kept, const std::vector<Eigen::Vector3f>& kept_normals);

  double voxel_size_m_ = 1.0;
  bool octants_ = true;
  // Columns over voxel x in [origin_x_, origin_x_ + columns_x_), y likewise (row-major, y outer); voxel
  // (x, y, z) is cells_[first_cell + z - z0] of its column.
  std::int64_t origin_x_ = 0, origin_y_ = 0, columns_x_ = 0, columns_y_ = 0;
  std::vector<Column> columns_;
  std::vector<Cell> cells_;
  std::size_t voxel_count_ = 0, planar_ = 0;
  std::vector<Eigen::Vector3f> points_, normals_;  ///< grouped by voxel and octant; zero normal where not planar
};

}  // namespace rivermap::map_store
