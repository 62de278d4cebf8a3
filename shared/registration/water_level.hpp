#pragma once
// The water level of a pass measured from the boat itself, as the paper does, instead of taken from a gauge:
// where a sweep found the water plane (water_plane.hpp: the LiDAR's up axis and height above the water) and
// the LiDAR's map height is known (from an RTK FIX through the lever arm on board, from the trajectory when a
// map is built), the water surface lies the plane's height below the LiDAR. Over many sweeps: a robust level,
// its spread, and its change during the pass (the tide).
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace rivermap::registration {

struct WaterLevelSample {
  double stamp_s = 0.0;
  double level_m = 0.0;  ///< map z of the water surface [m]
};

/// The LiDAR's map height from an antenna height: `up_lidar` is the map's up axis in the LiDAR frame and
/// `antenna_in_lidar_m` the lever arm, so that up . v is the lever arm's height whatever the heading.
double lidarHeightFromAntenna(double z_antenna_m, const Eigen::Vector3d& up_lidar, const Eigen::Vector3d& antenna_in_lidar_m);

struct WaterLevel {
  std::size_t samples = 0;     ///< used (within 3 spreads of the median)
  double level_m = 0.0;        ///< median map z of the water surface [m]
  double spread_m = 0.0;       ///< robust 1-sigma of one sample (1.4826 x the median absolute deviation) [m]
  double change_m_per_h = 0.0; ///< least-squares slope through the samples used [m/h]; 0 over less than 60 s
  double first_s = 0.0, last_s = 0.0;
};

struct WaterLevelSettings {
  std::size_t min_samples = 20;  ///< fewer: not measured
  double min_spread_m = 0.01;    ///< floor of the spread used to cut outliers [m]
};

/// nullopt with fewer than min_samples samples.
std::optional<WaterLevel> estimateWaterLevel(std::vector<WaterLevelSample> samples, const WaterLevelSettings& settings = {});

/// The measurement checks the gauge rather than replacing it: on the simulated passes the measured level lies
/// up to 4 cm off the truth (the RTK heights' own error over the samples, the mounting's calibration error),
/// and a level that moved by a millimetre with every edit of a trajectory would change every tile of a map.
/// A gauge that agrees within this is kept; one that does not (missing, mistyped, another day's) is replaced.
constexpr double kGaugeAgreement_m = 0.05;

struct ChosenWaterLevel {
  double level_m = 0.0;
  bool measured = false;  ///< the measurement replaced the gauge
};
ChosenWaterLevel chooseWaterLevel(double gauge_m, const std::optional<WaterLevel>& measured,
                                  double agreement_m = kGaugeAgreement_m);

}  // namespace rivermap::registration
