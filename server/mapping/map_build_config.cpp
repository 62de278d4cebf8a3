#include "server/mapping/map_build_config.hpp"

#include <cmath>
#include <string>

#include "shared/core/input_error.hpp"

namespace rivermap::mapping {

namespace {

void require(bool ok, const std::string& setting, double value, const std::string& why) {
  if (!ok) throw InputError("map build setting " + setting + " = " + std::to_string(value) + ": " + why);
}

bool wholeMultiple(double a, double b) {
  const double n = a / b;
  return std::abs(n - std::round(n)) < 1e-6 * std::max(1.0, n);
}

}  // namespace

void validate(const MapBuildConfig& c) {
  require(c.tile_size_m >= 1.0 && c.tile_size_m <= 10000.0 && c.tile_size_m == std::floor(c.tile_size_m), "tile size",
          c.tile_size_m, "must be a whole number of metres in [1, 10000] (Autoware reads tile corners as integers)");
  require(c.voxel_size_m >= 0.01 && c.voxel_size_m <= c.tile_size_m, "voxel size", c.voxel_size_m,
          "must be within [0.01 m, tile size]");
  require(wholeMultiple(c.tile_size_m, c.voxel_size_m), "voxel size", c.voxel_size_m,
          "the tile size must be a whole multiple of it (a voxel never straddles two tiles)");
  require(c.smoothing_radius_m >= 0.0 && c.smoothing_radius_m <= 2.0 * c.voxel_size_m, "smoothing radius",
          c.smoothing_radius_m, "must be within [0, 2 voxels] (the 26 neighbours are the reach)");
  require(std::isfinite(c.band_min_m) && std::isfinite(c.band_max_m) && c.band_min_m < c.band_max_m, "band min",
          c.band_min_m, "must be below band max (" + std::to_string(c.band_max_m) + ")");
  require(c.min_range_m >= 0.0 && c.min_range_m < c.max_range_m, "min range", c.min_range_m,
          "must be >= 0 and below max range (" + std::to_string(c.max_range_m) + ")");
  require(c.min_points_per_voxel >= 1, "min points per voxel", c.min_points_per_voxel, "must be >= 1");
  const TransientRemovalConfig& t = c.transient;
  require(t.resolution_m >= 0.05 && t.resolution_m <= 2.0, "octree resolution", t.resolution_m, "must be within [0.05, 2] m");
  require(wholeMultiple(c.tile_size_m, t.resolution_m), "octree resolution", t.resolution_m,
          "the tile size (" + std::to_string(c.tile_size_m) + " m) must be a whole multiple of it");
  require(t.sweep_step >= 1, "octree sweep step", t.sweep_step, "must be >= 1");
  require(t.max_range_m > 0.0, "octree max range", t.max_range_m, "must be > 0");
  require(t.band_margin_m >= 0.0, "octree band margin", t.band_margin_m, "must be >= 0");
  require(t.free_margin_m >= 0.0, "octree free margin", t.free_margin_m, "must be >= 0");
  require(t.free_margin_per_m >= 0.0 && t.free_margin_per_m < 1.0, "octree free margin per metre", t.free_margin_per_m,
          "must be within [0, 1)");
  require(t.free_probability > 0.0 && t.free_probability < 1.0, "free probability", t.free_probability,
          "must be within (0, 1)");
}

}  // namespace rivermap::mapping
