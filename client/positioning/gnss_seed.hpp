#pragma once
// GNSS seeding of the scan matching (method steps 2 and 4): where RTK FIX epochs bracket a sweep, the LiDAR
// position at the sweep's stamp comes from the antenna (interpolated between the two epochs) through the
// lever arm; the start pose of a pass from the first FIX epochs and the heading of their baseline.
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"

namespace rivermap::positioning {

struct SeedSettings {
  double max_epoch_gap_s = 0.25;  ///< both bracketing FIX epochs within this of each other (5 Hz: 0.2 s)
  /// Past the newest epoch (a boat uses only what has arrived): extrapolated at the last two epochs' velocity
  /// up to this long after the newest [s]; 0: never. A boat's 0.5 m/s^2 makes that 1 cm at 0.2 s.
  double max_extrapolation_s = 0.0;
};

/// LiDAR position in the map at `stamp_s`, with the LiDAR's orientation `R_map_lidar` for the lever arm;
/// nullopt unless two FIX epochs bracket the stamp (or, with max_extrapolation_s, the last two precede it
/// closely enough). `observations` must be sorted by time.
std::optional<Eigen::Vector3d> lidarPositionFromFix(const std::vector<GnssObservation>& observations, double stamp_s,
                                                    const Eigen::Matrix3d& R_map_lidar, const Extrinsics& extrinsics,
                                                    const SeedSettings& settings = {});

/// A LiDAR position from RTK FLOAT (or FIX) epochs bracketing `stamp_s`, with the larger of their horizontal
/// sigmas; nullopt unless both epochs are FLOAT or FIX and at least one is FLOAT. For bounding the odometry
/// where no FIX seeds it, never for seeding (FLOAT errs by decimetres, correlated over seconds).
struct FloatPosition {
  Eigen::Vector3d p_map_lidar = Eigen::Vector3d::Zero();
  double sigma_horizontal_m = 0.0;
};
std::optional<FloatPosition> lidarPositionFromFloat(const std::vector<GnssObservation>& observations, double stamp_s,
                                                    const Eigen::Matrix3d& R_map_lidar, const Extrinsics& extrinsics,
                                                    const SeedSettings& settings = {});

/// T_map_lidar at the first FIX epoch at or after `not_before_s` whose baseline heading is valid (moving,
/// not turning on the spot), level (roll = pitch = 0); nullopt when there is no such epoch. `stamp_s`
/// receives its time. `latest`: the last such epoch instead (a boat starting now, from what it has received).
std::optional<Eigen::Isometry3d> startPoseFromFix(const std::vector<GnssObservation>& observations,
                                                  const Extrinsics& extrinsics, double* stamp_s = nullptr,
                                                  double not_before_s = -1e300, bool latest = false);

}  // namespace rivermap::positioning
