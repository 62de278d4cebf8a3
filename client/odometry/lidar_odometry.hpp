#pragma once
// Scan-matching odometry at sensor rate: preprocess (deskew with the motion estimate, sample), match the
// sweep against the local map with LMedS ICP, seeded by an absolute prior when one is given (GNSS FIX
// through the lever arm) and by the constant-velocity motion model (the mean motion of the last second)
// otherwise, then add it to the map.
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "shared/registration/lmeds_icp.hpp"
#include "shared/registration/local_map.hpp"
#include "shared/registration/translation_search.hpp"
#include "shared/registration/water_plane.hpp"
#include "client/odometry/scan_preprocessor.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace rivermap::odometry {

/// The ICP settings of the odometry: the library's, with point-to-plane matching (when chosen) on planes
/// only (see IcpConfig::planes_only).
inline registration::IcpConfig odometryIcpDefaults() {
  registration::IcpConfig icp;
  icp.planes_only = true;
  return icp;
}

/// Sigmas per sweep and per axis of the sensor frame: x, y, z [m], roll, pitch, yaw [rad].
using AxisSigmas = std::array<double, 6>;

/// How well the motion model's guess is known. A guess is only as good as the velocity behind it: unknown at
/// a start without GNSS (a sensor may already move at 10 m/s), measured by every sweep whose match sees an
/// axis, and drifting by the acceleration on the axes a scan cannot see. The ICP's pull towards the guess
/// (IcpConfig::prior_information, its strength for a guess known to `nominal`) weakens as (nominal / sigma)^2;
/// a horizontal sigma above acquire_sigma_m means the guess may lie beyond ICP's reach: the translation is
/// searched for first, and degenerate directions are not held at a guess that is itself unknown.
struct MotionUncertainty {
  AxisSigmas unknown{1.0, 1.0, 0.1, 0.02, 0.02, 0.05};         ///< no velocity at all: 10 m/s, 30 deg/s at 10 Hz
  AxisSigmas nominal{0.02, 0.02, 0.02, 0.0018, 0.0018, 0.0018};  ///< at or below: the prior at full strength
  AxisSigmas measured{0.02, 0.02, 0.02, 0.002, 0.002, 0.002};    ///< a matched sweep measures its step to this
  /// The step changes this much per sweep: 0.5 m/s^2 and 0.15 rad/s^2 at 10 Hz. Sets how fast an axis the
  /// scans cannot see loses its velocity (a bare bank without GNSS: 5 cm of step after 10 s, 16 cm after 100 s).
  AxisSigmas change{0.005, 0.005, 0.005, 0.0015, 0.0015, 0.0015};
  double acquire_sigma_m = 0.25;
  registration::TranslationSearchConfig search;
};

struct OdometryConfig {
  PreprocessConfig preprocess;
  registration::LocalMapConfig map;
  registration::IcpConfig icp = odometryIcpDefaults();
  double sweep_duration_s = 0.1;  ///< 10 Hz sensors
  /// The constant-velocity motion model takes the mean motion over this many sweeps: from the last two
  /// alone, a few centimetres of jitter in two poses (a FIX blend) become a velocity error of decimetres
  /// per second, which a monotonous wall lets the boat keep for the whole stretch (demo survey, least
  /// squares: 0.117 m overall with 2, 0.067 m with 10). One second: a boat's speed barely changes in it.
  int motion_window_sweeps = 10;
  /// With the level prior on: the water plane of each sweep (registration/water_plane) replaces the prior's
  /// calm water where it is found. Scan matching alone leaves roll and pitch to the motion model along walls
  /// (demo survey: 1 deg RMS error against +-2.6 deg of wave motion); the water shows them every sweep.
  bool water_plane = true;
  registration::WaterPlaneConfig water;
  double water_level_m = 0.0;  ///< map z of the water surface (with icp.level_height_m: set by levelOnWater)
  MotionUncertainty motion;
};

/// Sets the level prior's heights for a boat whose sensor is mounted `sensor_height_m` above the water line
/// on water at `water_level_m` (map z); the caller turns `icp.level_prior` on or off.
inline void levelOnWater(OdometryConfig& config, double water_level_m, double sensor_height_m) {
  config.water_level_m = water_level_m;
  config.icp.level_height_m = water_level_m + sensor_height_m;
}

struct FrameEstimate {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_lidar = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d initial_guess = Eigen::Isometry3d::Identity();
  bool seeded_by_prior = false;
  bool matched = false;  ///< false for the first sweep and for sweeps with nothing to match
  bool searched = false;  ///< the motion model's guess was uncertain: the translation was searched for first
  double guess_sigma_m = 0.0;  ///< horizontal sigma of the motion model's guess (larger of x, y) [m]
  registration::IcpResult icp;
  std::optional<registration::WaterPlane> water;  ///< the water plane found in the sweep, if any
  PreprocessStats preprocess;
  double preprocess_ms = 0.0, register_ms = 0.0, map_ms = 0.0;
};

class LidarOdometry {
 public:
  explicit LidarOdometry(const OdometryConfig& config);

  /// Starts (or restarts) at T_map_lidar with an empty map; `motion_per_sweep` (T_previous_current over one
  /// sweep period) seeds the motion model, e.g. from GNSS, so a start in a degenerate stretch still moves,
  /// known to `motion_sigma` (default: not at all, MotionUncertainty::unknown).
  void reset(const Eigen::Isometry3d& T_map_lidar, const Eigen::Isometry3d& motion_per_sweep = Eigen::Isometry3d::Identity(),
             const std::optional<AxisSigmas>& motion_sigma = std::nullopt);
  /// One sweep. `prior` replaces the motion model as the initial guess (GNSS/SLAM seeding).
  FrameEstimate process(const io::LidarCloud& cloud, double stamp_s, const std::optional<Eigen::Isometry3d>& prior = std::nullopt);

  /// The same in two steps, for callers that fuse the match with other sensors before the sweep enters
  /// the map: match() estimates the pose, integrate() adds the sweep at the pose finally decided on.
  FrameEstimate match(const io::LidarCloud& cloud, double stamp_s, const std::optional<Eigen::Isometry3d>& prior = std::nullopt);
  void integrate(double stamp_s, const Eigen::Isometry3d& T_map_lidar, FrameEstimate* timing = nullptr);

  /// Moves the motion model's recent poses by `T_new_old` (T_new_old * pose): the pose was just corrected by
  /// that much from outside, and the velocity must not take the correction for motion.
  void shiftMotionHistory(const Eigen::Isometry3d& T_new_old);
  const registration::LocalMap& map() const { return map_; }
  /// The motion model's pose for a sweep at `stamp_s` (the initial guess when no prior is given).
  Eigen::Isometry3d predict(double stamp_s) const;
  /// How well the motion model's velocity is known after the last sweep (its step per sweep, sensor frame).
  AxisSigmas motionSigma() const;
  /// The sensor went unseen for a while (a silent LiDAR): its velocity in x and y is no longer known, so the
  /// next sweep is searched for around the last velocity's extrapolation.
  void loseMotion();
  /// The deskewed sweep of the last call, sensor frame at its first firing.
  const std::vector<Eigen::Vector3d>& lastDeskewed() const { return deskewed_; }

 private:
  OdometryConfig config_;
  ScanPreprocessor preprocessor_;
  registration::LmedsIcp icp_;
  registration::LocalMap map_;
  registration::WaterPlaneFinder water_;
  std::vector<Eigen::Vector3d> deskewed_, sampled_, to_insert_;
  Eigen::Isometry3d start_pose_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d seed_motion_ = Eigen::Isometry3d::Identity();
  int frames_since_prune_ = 0;
  std::vector<std::pair<double, Eigen::Isometry3d>> recent_;  ///< the last estimates, for the motion model
  AxisSigmas motion_variance_{};          ///< of the motion model's step [m^2, rad^2]
  std::array<bool, 6> last_informed_{};   ///< the axes the last match measured (set by match, used by integrate)

  registration::IcpConfig icpConfigFor(const AxisSigmas& guess_sigma, bool guess_unknown) const;
  void updateMotionVariance();
};

}  // namespace rivermap::odometry
