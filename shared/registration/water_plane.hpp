#pragma once
// The water surface around a boat as a level reference: the LiDAR's returns from the water within a few metres
// of the hull lie on one plane, whose normal is the map's up axis seen from the sensor and whose distance is
// the sensor's height above the water. From one sweep that gives roll, pitch and height to a few hundredths
// of a degree and a centimetre, where the walls of a river leave them weakly observed (scan matching alone
// tracks the demo boat's +-2.6 deg of roll and pitch with 1 deg RMS error).
//
// Candidates are the points near the expected water height (from the predicted attitude and the sensor's calm
// mounting height) within a short range, minus those whose 0.5 m column also holds points higher up (the foot
// of a wall, a hull, a pontoon). Of the near-horizontal planes through three candidates (RANSAC), the water is
// the one with the most inliers and nothing below it (a pontoon deck or a beach may hold more points, but the
// water lies under them); least squares over its inliers refines it. A fit with too few points, too little
// spread, or a normal or height far from the prediction is refused.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace rivermap::registration {

struct WaterPlaneConfig {
  double min_range_m = 2.0;          ///< horizontal range of candidates (closer: the boat itself)
  double max_range_m = 15.0;         ///< beyond it the returns graze the water (few, and thin)
  double slab_m = 0.3;               ///< candidates within this of the expected water height
  double column_m = 0.5;             ///< column size for the structure test
  double structure_min_m = 0.4;      ///< a point this far above the water or more marks its column as structure
  double structure_max_m = 2.5;      ///< ... up to this height (bridge decks above do not)
  double inlier_m = 0.04;            ///< inliers lie this close to the plane
  int ransac_attempts = 60;          ///< planes tried
  double below_m = 0.1;              ///< a candidate this far under a plane is "below" it
  double max_below_fraction = 0.1;   ///< a plane with more points below it (per inlier) is not the water
  std::size_t min_points = 30;       ///< inliers needed
  double min_spread_m = 1.0;         ///< the inliers' smaller horizontal standard deviation (both tilts seen)
  double max_rms_m = 0.03;           ///< of the inliers' distances to the plane
  double max_tilt_change_rad = 0.05; ///< refused when the normal is farther than this from the prediction
  double max_height_change_m = 0.1;  ///< refused when the height is farther than this from the expected one
  double sigma_rad = 0.0015;         ///< what the ICP is told: tilt 1-sigma of an accepted fit (~0.09 deg)
  double sigma_m = 0.01;             ///< and height 1-sigma
};

struct WaterPlane {
  Eigen::Vector3d up_sensor = Eigen::Vector3d::UnitZ();  ///< the water's upward normal in the sensor frame
  double height_m = 0.0;   ///< the sensor origin's height above the water surface [m]
  std::size_t points = 0;  ///< inliers
  double rms_m = 0.0;      ///< inliers' RMS distance to the plane [m]
};

class WaterPlaneFinder {
 public:
  explicit WaterPlaneFinder(const WaterPlaneConfig& config = {}) : config_(config) {}
  /// `points_sensor`: one sweep in the sensor frame; `up_sensor_guess`: the map's up axis in the sensor frame
  /// as predicted; `height_guess_m`: the sensor's expected height above the water (its calm mounting height:
  /// heave and squat stay within centimetres). Buffers are reused; the RANSAC sequence is deterministic.
  std::optional<WaterPlane> find(const std::vector<Eigen::Vector3d>& points_sensor, const Eigen::Vector3d& up_sensor_guess,
                                 double height_guess_m);
  const WaterPlaneConfig& config() const { return config_; }

 private:
  WaterPlaneConfig config_;
  std::vector<Eigen::Vector3d> candidates_;  ///< in the guessed level frame: x, y horizontal, z above the water
  std::vector<std::uint8_t> structure_;  ///< per column: structure above the water seen there
  std::uint64_t random_state_ = 0x853C49E6748FEA9Bull;
};

}  // namespace rivermap::registration
