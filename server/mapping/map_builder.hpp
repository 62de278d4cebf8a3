#pragma once
// Map building (issue 5, deliverable 1): survey passes and their trajectories -> deskewed sweeps in the map
// frame -> the height band above each pass's water -> voxel centroids -> transient points dropped with an
// OctoMap of the passes in time order -> points cut into square tiles. The result is in memory; writing the
// folder is map_folder_writer's job.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "server/mapping/map_build_config.hpp"
#include "server/mapping/occupancy_tiles.hpp"
#include "server/mapping/survey_pass.hpp"
#include "shared/geo/map_projection.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::mapping {

struct BuildStats {
  std::size_t sweeps_total = 0, sweeps_used = 0;  ///< over all passes; unused = not covered by the trajectory
  std::size_t returns = 0, returns_valid = 0, returns_in_band = 0;
  std::size_t voxels = 0;            ///< voxels with any return in the band
  std::size_t voxels_sparse = 0;     ///< dropped: fewer returns than min_points_per_voxel
  std::size_t voxels_transient = 0;  ///< dropped: later seen free (0 with transient removal off)
  std::size_t voxels_transient_candidates = 0;  ///< would be dropped (also counted with removal off)
  std::size_t map_points = 0;
  OccupancyStats occupancy;
  double seconds_reading = 0.0, seconds_occupancy = 0.0, seconds_total = 0.0;
};

struct BuiltTile {
  map::TileId id;
  std::vector<Eigen::Vector3f> points;  ///< map frame, in voxel order (deterministic)
  std::string bt;                       ///< OctoMap binary file of the tile (tile frame)
};

struct BuiltMap {
  geo::ProjectionSpec projection;
  double tile_size_m = 0.0, voxel_size_m = 0.0;
  map::HeightBand band;
  map::BuildSettings settings;
  std::vector<map::PassProvenance> passes;  ///< in time order
  std::vector<BuiltTile> tiles;             ///< sorted by id; every tile has at least one point
  BuildStats stats;
};

/// (what, done, total): what is a pass name, "map points" or "tiles".
using BuildProgress = std::function<void(const std::string& what, std::size_t done, std::size_t total)>;

/// Opens every pass (manifests, frame indices, trajectories; no sweep is read), in time order. Throws InputError
/// for a bad pass or trajectory, and when the passes are in different map frames (projections).
std::vector<SurveyPass> openPasses(const std::vector<PassInput>& inputs, const MapBuildConfig& config);

/// Throws InputError when the result holds no point (naming the band, the passes and what was dropped).
BuiltMap buildMap(const std::vector<SurveyPass>& passes, const MapBuildConfig& config, const BuildProgress& progress = {});

}  // namespace rivermap::mapping
