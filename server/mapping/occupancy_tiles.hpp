#pragma once
// OctoMap occupancy of the map area, one OcTree per map tile. OctoMap's keys are 16 bits (+-6.5 km at 0.2 m),
// too few for a river network in one tree, so each tile's tree has the tile's lower-left corner as origin
// (tile frame = map frame minus (x0, y0, 0)). Sweeps are cast as OctoMap's insertPointCloud does (one ray per
// endpoint voxel; endpoint voxels hit, crossed voxels missed, hit wins within a sweep), except that a ray marks
// nothing free near its end (a margin that grows with range): at grazing incidence a ray runs inside a wall's
// surface voxels for a while before it ends, and would otherwise clear the wall itself.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "shared/map/tile_id.hpp"

namespace rivermap::mapping {

struct OccupancyStats {
  std::size_t sweeps = 0, rays = 0, hit_updates = 0, miss_updates = 0;
  std::size_t trees = 0, leaves = 0, memory_bytes = 0;  ///< after finish()
};

class OccupancyTiles {
 public:
  /// tile_size_m must be a whole multiple of resolution_m (checked by validate(MapBuildConfig)).
  OccupancyTiles(double resolution_m, double tile_size_m, double free_margin_m, double free_margin_per_m);
  ~OccupancyTiles();
  OccupancyTiles(const OccupancyTiles&) = delete;
  OccupancyTiles& operator=(const OccupancyTiles&) = delete;

  /// One sweep: endpoints[i] was seen from origins[i] (map frame). Buffers are reused across sweeps.
  void insertSweep(const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3d>& endpoints);
  /// Only the endpoints of a sweep (one hit per endpoint voxel, no ray): the builder records presence from every
  /// sweep, since an object that appears in a later pass must outvote the free space seen before, but casts
  /// the expensive free space of only every n-th sweep (neighbouring sweeps see nearly the same).
  void insertHits(const std::vector<Eigen::Vector3d>& endpoints);
  /// Updates the inner nodes (insertion is lazy); call once after the last sweep, before the queries.
  void finish();

  /// Occupancy probability of the leaf holding p; nullopt where nothing was observed.
  std::optional<double> occupancy(const Eigen::Vector3d& p_map) const;
  /// Whether a point at p was seen free: its leaf ends below free_probability, and none of the 2 x 2 x 2 leaves
  /// whose centres surround p is occupied (>= 0.5). The second test keeps surfaces that lie on a leaf boundary,
  /// whose returns straddle two leaves, one of them crossed by rays that graze the surface (a cabin roof a few
  /// cm below the sensor).
  bool seenFree(const Eigen::Vector3d& p_map, double free_probability) const;

  /// The tile's tree as an OctoMap binary file (.bt, with header), in the tile frame; an empty tree for a tile
  /// without observations. Converts that tree to maximum likelihood and prunes it: query occupancy() first.
  std::string binaryTile(map::TileId tile);

  const OccupancyStats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  OccupancyStats stats_;
};

}  // namespace rivermap::mapping
