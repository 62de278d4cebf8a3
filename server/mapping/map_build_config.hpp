#pragma once
// Settings of a map build, with the defaults rivermap-map uses (docs/map-format.md explains each choice).
#include <string>

namespace rivermap::mapping {

/// OctoMap occupancy over the height band, to drop what later observations saw as free (moored boats that
/// left). The trees also become the tiles' .bt files.
struct TransientRemovalConfig {
  bool enabled = true;          ///< false: the trees are still built and written, but no point is dropped
  double resolution_m = 0.2;    ///< leaf size; the tile size must be a whole multiple of it
  int sweep_step = 4;           ///< every n-th sweep casts rays; every sweep records its hits (insertHits)
  double max_range_m = 40.0;    ///< longer rays are not cast: grazing rays along a wall would clear it
  double band_margin_m = 0.5;   ///< the trees cover the band widened by this (below and above)
  // A ray marks nothing free within max(free_margin_m, free_margin_per_m * range) of its end: at grazing incidence
  // on a wall at lateral distance L, a ray runs inside the wall's surface voxels for about resolution * range / L.
  double free_margin_m = 0.4;
  double free_margin_per_m = 0.03;  ///< 0.2 m leaves, walls >= ~7 m away
  double free_probability = 0.3;  ///< a map point whose voxel ends below this occupancy is dropped
};

struct MapBuildConfig {
  std::string lidar;             ///< LiDAR the points come from; empty: each pass's first LiDAR
  double tile_size_m = 50.0;     ///< whole metres (Autoware reads tile corners as integers)
  double voxel_size_m = 0.1;     ///< one point per voxel
  double smoothing_radius_m = 0.15;  ///< a point is the mean of the returns of neighbouring voxels this near (0: centroid)
  /// Kept band above each pass's water level: 1.5-6 m, the walls, their tops, the first storeys behind them
  /// and bridge decks (the paper keeps 1.5-2.5 m, `--band 1.5:2.5`). Measured on demo (docs/relocalization.md):
  /// relocalization against the ground-truth map succeeds in 99.8 / 100 % of the cases with it and in
  /// 92.0 / 92.4 % with the paper's band, whose bare revetments leave the position along the bank open. The
  /// high points need a good tilt in the trajectory (the odometry's water plane, docs/odometry.md).
  double band_min_m = 1.5;
  double band_max_m = 6.0;
  double min_range_m = 2.0;      ///< closer returns are the boat itself
  double max_range_m = 80.0;     ///< farther returns carry more of the pose's rotation error
  int min_points_per_voxel = 2;  ///< voxels with fewer returns are spikes, dropped
  TransientRemovalConfig transient;
};

/// Throws InputError naming the setting when one is out of range or the sizes do not nest (tile a whole
/// number of metres and of octree leaves; voxel size positive; band min below max; ...).
void validate(const MapBuildConfig& config);

}  // namespace rivermap::mapping
