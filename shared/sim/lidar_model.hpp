#pragma once
// A spinning Velodyne on the moving boat: each azimuth step fires from the sensor pose at its own time, so
// the sweep is distorted by the motion as on the real sensor. Range noise, dropout, spikes, mixed pixels at
// edges, rare water returns near the boat (on waves, fewer at grazing angles), other vessels where they are
// at each firing. Points are written in the sensor frame at their firing time.
#include <cstdint>
#include <random>
#include <vector>

#include "shared/io/lidar_pcd.hpp"
#include "shared/sim/boat_motion.hpp"
#include "shared/sim/moving_vessels.hpp"
#include "shared/sim/ray_caster.hpp"
#include "shared/sim/scenario.hpp"
#include "shared/sim/velodyne_beams.hpp"
#include "shared/sim/water_surface.hpp"

namespace rivermap::sim {

struct ScanCounts {
  std::size_t rays = 0, returns = 0, water_returns = 0, spikes = 0, mixed_pixels = 0, dropped = 0;
};

/// One sweep as the sensor fires it, for writing packets: step k (rotor azimuth k * 360 / steps deg, at
/// k * sweep / steps after the sweep's start), laser id l at [k * lasers + l]; range 0 = no return.
struct SweepFirings {
  std::size_t steps = 0, lasers = 0;
  std::vector<float> range_m;
  std::vector<std::uint8_t> intensity;  ///< the point's intensity, 0..255 (the packets' reflectivity)
};

/// The rotor step of `config` [deg]: its own, or the sensor's firing-sequence time at its rate.
double azimuthStep_deg(const LidarConfig& config);

class LidarModel {
 public:
  /// Fires from the configured mount over flat water, or from `T_body_sensor_true` (where the sensor really
  /// sits) over `water`.
  LidarModel(const LidarConfig& config, const RayCaster& caster, double water_level_m);
  LidarModel(const LidarConfig& config, const RayCaster& caster, const WaterSurface& water,
             const Eigen::Isometry3d& T_body_sensor_true);

  /// One sweep starting at `stamp_s`. `cloud` is cleared and refilled (its capacity is reused).
  ScanCounts scan(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, io::LidarCloud& cloud) const;
  /// The same sweep (the same seed gives the same returns) as firings, for a capture.
  ScanCounts scanFirings(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, SweepFirings& firings) const;
  const std::vector<LaserBeam>& beams() const { return beams_; }
  std::size_t stepsPerSweep() const { return steps_; }

  double sweepDuration_s() const { return 1.0 / config_.rate_hz; }
  std::size_t raysPerSweep() const { return beams_.size() * steps_; }
  const LidarConfig& config() const { return config_; }
  /// Other vessels moving during the sweep (not owned; null or empty: none).
  void setVessels(const MovingVessels* vessels) { vessels_ = vessels; }

 private:
  LidarConfig config_;
  const RayCaster& caster_;
  WaterSurface water_;
  const MovingVessels* vessels_ = nullptr;
  std::vector<LaserBeam> beams_;
  std::size_t steps_;
  Eigen::Isometry3d T_body_sensor_;

  double waterReturnProbability(double direction_z) const;
  bool weakReturnLost(double range_m, float intensity, std::mt19937_64& rng) const;
  template <typename OnReturn>
  ScanCounts fire(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, OnReturn&& on_return) const;
};

}  // namespace rivermap::sim
