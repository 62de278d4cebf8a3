#include "server/mapping/map_builder.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include "server/mapping/projection_match.hpp"
#include "server/mapping/sweep_projector.hpp"
#include "server/mapping/voxel_centroids.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::mapping {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

map::BuildSettings settingsOf(const MapBuildConfig& c, const std::vector<SurveyPass>& passes) {
  map::BuildSettings s;
  s.lidar = passes.front().lidar();
  s.min_range_m = c.min_range_m;
  s.max_range_m = c.max_range_m;
  s.min_points_per_voxel = c.min_points_per_voxel;
  s.smoothing_radius_m = c.smoothing_radius_m;
  s.transient_removal = c.transient.enabled;
  s.octree_resolution_m = c.transient.resolution_m;
  s.octree_sweep_step = c.transient.sweep_step;
  s.octree_max_range_m = c.transient.max_range_m;
  s.octree_band_margin_m = c.transient.band_margin_m;
  s.octree_free_margin_m = c.transient.free_margin_m;
  s.octree_free_margin_per_m = c.transient.free_margin_per_m;
  s.free_probability = c.transient.free_probability;
  return s;
}

/// Every sweep of one pass: band points into the voxel sums, every n-th sweep's rays into the occupancy trees.
class PassIntegrator {
 public:
  PassIntegrator(const MapBuildConfig& config, VoxelCentroids& voxels, OccupancyTiles& occupancy, BuildStats& stats)
      : config_(config), voxels_(voxels), occupancy_(occupancy), stats_(stats),
        projector_(config.min_range_m, config.max_range_m) {}

  void integrate(const SurveyPass& pass, const BuildProgress& progress) {
    const double water_m = pass.waterLevel_m();
    const double band_low = water_m + config_.band_min_m, band_high = water_m + config_.band_max_m;
    const double tree_low = band_low - config_.transient.band_margin_m;
    const double tree_high = band_high + config_.transient.band_margin_m;
    const auto max_ray_m = static_cast<float>(config_.transient.max_range_m);
    const auto& sweeps = pass.sweeps();
    const std::string& name = pass.dataset().manifest().pass;
    for (std::size_t i = 0; i < sweeps.size(); ++i) {
      const SweepPoses& sweep = sweeps[i];
      auto start = Clock::now();
      pass.dataset().loadFrame(pass.lidar(), sweep.frame, cloud_);
      projector_.project(cloud_, sweep.T_map_lidar_start, sweep.T_map_lidar_end, pass.sweepDuration_s(), projected_);
      stats_.returns += cloud_.size();
      stats_.returns_valid += projected_.points_map.size();
      for (const auto& p : projected_.points_map) {
        if (p.z() < band_low || p.z() > band_high) continue;
        voxels_.add(p);
        ++stats_.returns_in_band;
      }
      stats_.seconds_reading += secondsSince(start);
      start = Clock::now();
      ray_origins_.clear(), ray_ends_.clear();
      for (std::size_t k = 0; k < projected_.points_map.size(); ++k) {
        const Eigen::Vector3d& p = projected_.points_map[k];
        if (p.z() < tree_low || p.z() > tree_high || projected_.range_m[k] > max_ray_m) continue;
        ray_origins_.push_back(projected_.origins_map[k]);
        ray_ends_.push_back(p);
      }
      // Presence from every sweep, free space (rays) from every n-th: see OccupancyTiles::insertHits.
      if (i % static_cast<std::size_t>(config_.transient.sweep_step) == 0) occupancy_.insertSweep(ray_origins_, ray_ends_);
      else occupancy_.insertHits(ray_ends_);
      stats_.seconds_occupancy += secondsSince(start);
      if (progress) progress(name, i + 1, sweeps.size());
    }
  }

 private:
  const MapBuildConfig& config_;
  VoxelCentroids& voxels_;
  OccupancyTiles& occupancy_;
  BuildStats& stats_;
  SweepProjector projector_;
  // Kept across sweeps (no allocation per sweep once they have grown).
  io::LidarCloud cloud_;
  ProjectedSweep projected_;
  std::vector<Eigen::Vector3d> ray_origins_, ray_ends_;
};

std::string describeBand(const MapBuildConfig& c) {
  return "[" + std::to_string(c.band_min_m) + ", " + std::to_string(c.band_max_m) + "] m above the water";
}

}  // namespace

std::vector<SurveyPass> openPasses(const std::vector<PassInput>& inputs, const MapBuildConfig& config) {
  if (inputs.empty()) throw InputError("no survey pass given (--pass DIR:TRAJ.tum)");
  std::vector<SurveyPass> passes;
  for (const auto& input : inputs) passes.push_back(SurveyPass::open(input, config.lidar));
  std::stable_sort(passes.begin(), passes.end(),
                   [](const SurveyPass& a, const SurveyPass& b) { return a.startStamp_s() < b.startStamp_s(); });
  const auto& first = passes.front().dataset().manifest().projection;
  for (const auto& pass : passes) {
    const auto& projection = pass.dataset().manifest().projection;
    if (!sameProjection(projection, first))
      throw InputError(pass.dataset().folder().string() + ": its map frame (" + describeProjection(projection) +
                       ") is not that of " + passes.front().dataset().folder().string() + " (" +
                       describeProjection(first) + "); one map holds one frame");
  }
  return passes;
}

BuiltMap buildMap(const std::vector<SurveyPass>& passes, const MapBuildConfig& config, const BuildProgress& progress) {
  validate(config);
  if (passes.empty()) throw InputError("no survey pass given");
  const auto started = Clock::now();
  BuiltMap out;
  out.projection = passes.front().dataset().manifest().projection;
  out.tile_size_m = config.tile_size_m;
  out.voxel_size_m = config.voxel_size_m;
  out.settings = settingsOf(config, passes);
  out.band.above_water_min_m = config.band_min_m;
  out.band.above_water_max_m = config.band_max_m;
  out.band.map_z_min_m = passes.front().waterLevel_m() + config.band_min_m;
  out.band.map_z_max_m = passes.front().waterLevel_m() + config.band_max_m;
  BuildStats& stats = out.stats;

  VoxelCentroids voxels(config.voxel_size_m);
  OccupancyTiles occupancy(config.transient.resolution_m, config.tile_size_m, config.transient.free_margin_m,
                           config.transient.free_margin_per_m);
  PassIntegrator integrator(config, voxels, occupancy, stats);
  for (const auto& pass : passes) {
    out.passes.push_back(pass.provenance());
    out.band.map_z_min_m = std::min(out.band.map_z_min_m, pass.waterLevel_m() + config.band_min_m);
    out.band.map_z_max_m = std::max(out.band.map_z_max_m, pass.waterLevel_m() + config.band_max_m);
    stats.sweeps_total += pass.sweepCount();
    stats.sweeps_used += pass.sweeps().size();
    integrator.integrate(pass, progress);
  }
  occupancy.finish();
  stats.occupancy = occupancy.stats();
  stats.voxels = voxels.voxelCount();

  // Centroids, less the transient ones, into tiles. A point's tile comes from its float coordinates, the ones
  // the PCD holds, so that rounding can never put a point outside its tile's square.
  const auto centroids = voxels.centroids(static_cast<std::uint32_t>(config.min_points_per_voxel), config.smoothing_radius_m);
  stats.voxels_sparse = voxels.sparseCount(static_cast<std::uint32_t>(config.min_points_per_voxel));
  std::map<map::TileId, BuiltTile> tiles;
  for (std::size_t i = 0; i < centroids.size(); ++i) {
    const Eigen::Vector3d& c = centroids[i].centroid_m;
    if (occupancy.seenFree(c, config.transient.free_probability)) {
      ++stats.voxels_transient_candidates;
      if (config.transient.enabled) {
        ++stats.voxels_transient;
        continue;
      }
    }
    const Eigen::Vector3f p = c.cast<float>();
    const map::TileId id = map::tileOf(p.x(), p.y(), config.tile_size_m);
    BuiltTile& tile = tiles[id];
    tile.id = id;
    tile.points.push_back(p);
    if (progress && (i + 1) % 65536 == 0) progress("map points", i + 1, centroids.size());
  }
  if (tiles.empty())
    throw InputError("the map is empty: no point of " + std::to_string(stats.sweeps_used) + " sweeps (" +
                     std::to_string(stats.returns_valid) + " valid returns, " + std::to_string(stats.returns_in_band) +
                     " in the band " + describeBand(config) + ", " + std::to_string(stats.voxels_sparse) +
                     " sparse voxels, " + std::to_string(stats.voxels_transient) +
                     " transient) is left; check the band, the water level and the trajectory");
  std::size_t done = 0;
  for (auto& [id, tile] : tiles) {
    tile.bt = occupancy.binaryTile(id);
    stats.map_points += tile.points.size();
    out.tiles.push_back(std::move(tile));
    if (progress) progress("tiles", ++done, tiles.size());
  }
  stats.seconds_total = secondsSince(started);
  return out;
}

}  // namespace rivermap::mapping
