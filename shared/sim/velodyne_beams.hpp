#pragma once
// Beam layout of the simulated Velodyne sensors: elevation and azimuth offset of each laser, the firing time
// within a firing sequence, and the ROS "ring", all from shared/velodyne's nominal calibration and timing
// tables, so that a simulated capture decodes back onto the beams that made it.
#include <cstdint>
#include <string>
#include <vector>

namespace rivermap::sim {

struct LaserBeam {
  double elevation_rad = 0.0;
  double azimuth_offset_rad = 0.0;  ///< added to the rotor azimuth (the VLP-32C's staggered lasers)
  double firing_offset_s = 0.0;     ///< after the start of the firing sequence
  std::uint16_t ring = 0;           ///< index by elevation, 0 = lowest (as the ROS velodyne driver)
};

/// Lasers in laser-id order (the channel order of the sensor's packets). Throws InputError for a model other
/// than VLP-32C, VLP-16 or HDL-32E.
std::vector<LaserBeam> velodyneBeams(const std::string& model);

}  // namespace rivermap::sim
