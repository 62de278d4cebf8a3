#pragma once
// map.json, the manifest of a map folder (docs/map-format.md): what the tiles are, how they were made and from
// which survey passes. The tile store trusts nothing else: every tile file is checked against its SHA-256 here.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shared/geo/map_projection.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::map {

constexpr int kMapFormatVersion = 1;

/// The height band the map keeps: relative to each pass's water level, and the absolute map-z span that gave.
struct HeightBand {
  double above_water_min_m = 1.5;  ///< paper: 1.5 m above the water
  double above_water_max_m = 2.5;  ///< paper: 2.5 m
  double map_z_min_m = 0.0;        ///< lowest band bottom over the passes (water level + above_water_min_m)
  double map_z_max_m = 0.0;        ///< highest band top over the passes
};

/// How the builder was set (recorded so that a map can be rebuilt the same way).
struct BuildSettings {
  std::string lidar;                  ///< LiDAR of the passes the points come from
  double min_range_m = 0.0;           ///< returns closer than this were dropped (the boat itself)
  double max_range_m = 0.0;           ///< and farther than this
  int min_points_per_voxel = 1;       ///< voxels with fewer returns were dropped (spikes)
  double smoothing_radius_m = 0.0;    ///< a point is the mean of the returns of neighbouring voxels this near
  bool transient_removal = true;      ///< points whose voxel was later seen free were dropped
  double octree_resolution_m = 0.2;   ///< leaf size of the .bt trees
  int octree_sweep_step = 1;          ///< every n-th sweep went into the occupancy trees
  double octree_max_range_m = 0.0;    ///< rays longer than this were not cast
  double octree_band_margin_m = 0.0;  ///< the trees cover the height band widened by this, below and above
  double octree_free_margin_m = 0.0;      ///< a ray marked nothing free within max(this, per_m * range) of its end
  double octree_free_margin_per_m = 0.0;
  double free_probability = 0.0;      ///< a map point is dropped when its voxel ends below this occupancy
};

/// GNSS solution shares over the epochs of a pass's NMEA log (fractions of `epochs`, summing to 1).
struct GnssQuality {
  std::size_t epochs = 0;
  double fixed = 0.0;  ///< RTK FIX
  double float_ = 0.0; ///< RTK FLOAT (written "float")
  double other = 0.0;  ///< single, DGPS, PPS, dead reckoning, ...
  double none = 0.0;   ///< no solution
};

/// One survey pass the map was built from.
struct PassProvenance {
  std::string folder;         ///< pass folder as an absolute path at build time
  std::string scenario;       ///< from the pass manifest
  std::string pass;           ///< pass name
  std::string start_utc;      ///< ISO 8601
  double water_level_m = 0.0; ///< map z of the water during the pass (what the band was cut at)
  double gauge_water_level_m = 0.0;       ///< the pass manifest's value
  std::string water_level_source = "gauge";  ///< "gauge", or "measured" where the measurement disagreed with it
  std::optional<double> measured_water_level_m;  ///< from the pass's sweeps; nullopt: too few saw the water
  std::string trajectory;     ///< "ground-truth" or the absolute path of the TUM file of T_map_lidar used
  std::size_t sweeps_total = 0;  ///< sweeps of the LiDAR in the pass
  std::size_t sweeps_used = 0;   ///< sweeps the trajectory covered (the rest were skipped)
  GnssQuality gnss;
};

struct TileEntry {
  TileId id;
  std::string pcd;         ///< "tiles/<stem>.pcd", relative to the map folder
  std::string bt;          ///< "tiles/<stem>.bt"
  std::size_t points = 0;  ///< points in the PCD
  long long version = 1;   ///< 1 when the tile first appears, +1 on every build that changes either file
  std::string pcd_sha256;  ///< lowercase hex of the PCD file
  std::string bt_sha256;   ///< lowercase hex of the .bt file
  /// The relocalizer's search structures, built at map build time ("tiles/<stem>.search", server/map_store/
  /// tile_search_file); empty when the map has none (the server then builds them when it loads the tile).
  std::string search;
  std::string search_sha256;
  Eigen::Vector3d bounds_min_m = Eigen::Vector3d::Zero();  ///< of the PCD's points, map frame
  Eigen::Vector3d bounds_max_m = Eigen::Vector3d::Zero();
};

/// A change the fleet saw and the shore server applied (server/map_update, docs/service.md "Map updates"):
/// what it was, where, and who saw it how often.
struct MapUpdateRecord {
  long long map_version = 0;  ///< the map version that first held it
  std::string applied_utc;    ///< ISO 8601
  std::string kind;           ///< "added" or "removed"
  std::size_t voxels = 0;     ///< of voxel_m
  double voxel_m = 0.5;
  std::size_t points_added = 0, points_removed = 0;  ///< in the tiles' PCDs
  std::vector<TileId> tiles;  ///< whose files it changed
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero(), max_m = Eigen::Vector3d::Zero();  ///< its voxels' box, map frame
  std::vector<std::string> boats;  ///< that saw it
  std::vector<std::string> days;   ///< UTC dates (YYYY-MM-DD) on which they saw it
  std::string first_seen_utc, last_seen_utc;
  std::size_t votes_changed = 0, votes_same = 0;  ///< scan votes of its voxels that saw the change / the map as it was
};

struct MapManifest {
  int format_version = kMapFormatVersion;
  long long map_version = 1;  ///< +1 on every build that changes a tile (adds, changes or removes one)
  std::string built_utc;      ///< ISO 8601 time of the build that wrote this version
  geo::ProjectionSpec projection;
  double tile_size_m = 50.0;   ///< a whole number of metres (Autoware reads tile corners as integers)
  double voxel_size_m = 0.1;   ///< downsampling voxel; one point (the centroid) per voxel
  HeightBand band;
  BuildSettings build;
  std::vector<PassProvenance> passes;
  std::vector<TileEntry> tiles;  ///< sorted by TileId, each id once
  /// The fleet's changes applied since the passes' build, oldest first ("updates"; absent in maps before
  /// 2026-12-21 and in a map just built, which starts from its passes again).
  std::vector<MapUpdateRecord> updates;

  const TileEntry* findTile(TileId id) const;  ///< nullptr when the map has no such tile
  std::size_t pointCount() const;
};

/// The relative paths a tile's files have in a map folder: "tiles/<stem>.pcd" and "tiles/<stem>.bt".
std::string tilePcdPath(TileId id);
std::string tileBtPath(TileId id);
std::string tileSearchPath(TileId id);

/// Keys in alphabetical order, tiles sorted; atomic (temporary file, then rename).
void writeMapManifest(const std::filesystem::path& path, const MapManifest& manifest);
/// Checks every field; throws InputError "<path>: field <name>: ..." for a missing, mistyped or invalid one.
MapManifest readMapManifest(const std::filesystem::path& path);

}  // namespace rivermap::map
