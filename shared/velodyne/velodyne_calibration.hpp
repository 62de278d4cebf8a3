#pragma once
// Per-laser calibration of a Velodyne in the ROS velodyne_pointcloud YAML format (as VeloView and the ROS
// driver ship them): a top-level `lasers` sequence of maps with laser_id, rot_correction and vert_correction
// [rad], dist_correction, dist_correction_x/_y, vert_offset_correction, horiz_offset_correction [m], optional
// two_pt_correction_available (default false, as ROS), and optional top-level num_lasers and
// distance_resolution [m]. focal_distance, focal_slope, min/max_intensity are read by nobody here: rivermap
// keeps the sensor's raw reflectivity as intensity.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "shared/velodyne/velodyne_model.hpp"

namespace rivermap::velodyne {

struct LaserCalibration {
  int laser_id = 0;
  double rot_correction_rad = 0.0;   ///< subtracted from the firing azimuth (clockwise), as ROS does
  double vert_correction_rad = 0.0;  ///< elevation, positive up
  double dist_correction_m = 0.0;    ///< added to every range
  double dist_correction_x_m = 0.0;  ///< two-point correction at x = 2.4 m (used only when available)
  double dist_correction_y_m = 0.0;  ///< two-point correction at y = 1.93 m (used only when available)
  double vert_offset_correction_m = 0.0;   ///< height of the laser's origin above the sensor origin
  double horiz_offset_correction_m = 0.0;  ///< lateral offset of the laser's origin
  bool two_pt_correction_available = false;
  std::uint16_t ring = 0;  ///< 0 = lowest elevation (set from vert_correction)
};

struct VelodyneCalibration {
  double distance_resolution_m = 0.002;
  std::vector<LaserCalibration> lasers;  ///< index = laser_id = channel in the block (mod 16 for the VLP-16)
};

/// Reads a calibration for `model`: every laser id 0..laserCount(model)-1 exactly once. Throws InputError
/// naming the file and the laser (missing id, repeated id, missing or non-numeric field, more lasers than the
/// model has, YAML syntax).
VelodyneCalibration readVelodyneCalibration(const std::filesystem::path& path, VelodyneModel model);

/// The manuals' nominal table (vertical angles, and the VLP-32C's azimuth offsets) when no file is given.
VelodyneCalibration nominalCalibration(VelodyneModel model);

/// Writes `calibration` in the same ROS YAML format (atomically); throws std::runtime_error naming the file.
void writeVelodyneCalibration(const std::filesystem::path& path, const VelodyneCalibration& calibration);

/// ring = rank of vert_correction (ties by laser id), so ring 0 is the lowest beam, as the ROS driver numbers.
void assignRingsByElevation(VelodyneCalibration& calibration);

}  // namespace rivermap::velodyne
