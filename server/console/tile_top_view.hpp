#pragma once
// A map tile drawn from above for the console's map: a PNG, one pixel per cell, each cell coloured by the
// highest point in it over the map's height band, transparent where the tile has no point.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace rivermap::console {

struct TopViewSettings {
  double cell_m = 0.5;  ///< coarse enough that a wall stays a visible line when the map is zoomed out
  double z_low_m = 0.0;   ///< the colour ramp's ends (the map's band)
  double z_high_m = 1.0;
};

/// PNG bytes of the square [origin, origin + tile_size_m) in map x and y; non-finite points are skipped.
std::string renderTopViewPng(const std::vector<Eigen::Vector3f>& points_map, const Eigen::Vector2d& origin_m,
                             double tile_size_m, const TopViewSettings& settings);

}  // namespace rivermap::console
