#include "shared/sim/lidar_model.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "shared/core/input_error.hpp"
#include "shared/velodyne/velodyne_model.hpp"

namespace rivermap::sim {

namespace {
constexpr double kMixedPixelJump_m = 0.5;
constexpr float kWaterIntensity = 3.0f;
constexpr float kHullReflectivity = 0.45f;  // painted hulls of passing vessels
constexpr double kFoliageGapFraction = 0.5;  // of the beams that reach a canopy, those that pass through it
}  // namespace

double azimuthStep_deg(const LidarConfig& config) {
  if (config.azimuth_step_deg > 0.0) return config.azimuth_step_deg;
  const auto model = velodyne::parseVelodyneModel(config.model);
  if (!model) throw InputError("lidar '" + config.name + "': unknown model '" + config.model + "'");
  const double sequence_s = velodyne::blockDuration_s(*model) / velodyne::sequencesPerBlock(*model);
  return 360.0 * config.rate_hz * sequence_s;
}

LidarModel::LidarModel(const LidarConfig& config, const RayCaster& caster, double water_level_m)
    : LidarModel(config, caster, WaterSurface{water_level_m}, config.T_body_sensor.transform()) {}

LidarModel::LidarModel(const LidarConfig& config, const RayCaster& caster, const WaterSurface& water,
                       const Eigen::Isometry3d& T_body_sensor_true)
    : config_(config), caster_(caster), water_(water), beams_(velodyneBeams(config.model)),
      steps_(static_cast<std::size_t>(std::lround(360.0 / azimuthStep_deg(config)))),
      T_body_sensor_(T_body_sensor_true) {}

bool LidarModel::weakReturnLost(double range_m, float intensity, std::mt19937_64& rng) const {
  if (config_.range_dropout_fraction <= 0.0) return false;  // no draw: the other returns keep their noise
  // A return's signal falls with the square of the range and with the surface's reflectance at that angle
  // (the intensity): a wall of reflectance 0.35 seen face on at the maximum range is lost with the configured
  // fraction, darker, more oblique or farther ones more often, near ones almost never.
  const double reflectance = std::max(0.05, static_cast<double>(intensity) / 255.0);
  const double range_share = range_m / config_.max_range_m;
  const double weakness = std::min(1.0, range_share * range_share * 0.35 / reflectance);
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < config_.range_dropout_fraction * weakness;
}

double LidarModel::waterReturnProbability(double direction_z) const {
  if (!water_.returns) return 0.0;
  if (!config_.water_grazing_falloff) return config_.water_return_probability;
  // Water sends light back mostly near the vertical: the configured probability holds for rays 30 deg or more
  // below the horizon and falls with the square of the ray's steepness below that.
  const double steepness = std::min(1.0, std::abs(direction_z) / 0.5);
  return config_.water_return_probability * steepness * steepness;
}

template <typename OnReturn>
ScanCounts LidarModel::fire(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, OnReturn&& on_return) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> range_noise(0.0, config_.range_noise_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ScanCounts counts;
  const double step_s = sweepDuration_s() / static_cast<double>(steps_);
  const double step_rad = 2.0 * M_PI / static_cast<double>(steps_);
  const double spin_rad_per_s = 2.0 * M_PI * config_.rate_hz;
  std::vector<double> previous_range(beams_.size(), -1.0);  // per laser, for mixed pixels at edges
  std::vector<PreparedBox> hulls;  // the moving vessels at this firing (they move millimetres per step)
  for (std::size_t k = 0; k < steps_; ++k) {
    const double t_step = static_cast<double>(k) * step_s;
    const Eigen::Isometry3d T_map_sensor = boat.T_map_body(stamp_s + t_step) * T_body_sensor_;
    const Eigen::Vector3d origin = T_map_sensor.translation();
    const double rotor_rad = static_cast<double>(k) * step_rad;
    if (vessels_ != nullptr) vessels_->hullsAt(stamp_s + t_step, hulls);
    for (std::size_t laser = 0; laser < beams_.size(); ++laser) {
      const LaserBeam& beam = beams_[laser];
      ++counts.rays;
      // Clockwise rotor, x forward, y left (the ROS velodyne convention); the rotor turns on while the lasers
      // of a sequence fire one after another.
      const double azimuth = rotor_rad + spin_rad_per_s * beam.firing_offset_s + beam.azimuth_offset_rad;
      const Eigen::Vector3d d_sensor(std::cos(beam.elevation_rad) * std::cos(azimuth),
                                     -std::cos(beam.elevation_rad) * std::sin(azimuth), std::sin(beam.elevation_rad));
      const Eigen::Vector3d d_map = T_map_sensor.linear() * d_sensor;
      // Nothing beyond the water surface can be seen: cast only up to it.
      const double t_water = d_map.z() < 0.0 ? (water_.level_m - origin.z()) / d_map.z() : -1.0;
      const bool reaches_water = t_water > 0.0 && t_water < config_.max_range_m;
      RayHit hit;
      bool solid = caster_.cast(origin, d_map, reaches_water ? t_water : config_.max_range_m, hit);
      // Foliage lets part of the beams through its gaps, on to whatever is behind (the canopy box is left from
      // inside, so the next cast starts beyond it).
      const double limit_m = reaches_water ? t_water : config_.max_range_m;
      for (int through = 0; solid && through < 3 &&
                            isFoliage(caster_.boxes()[static_cast<std::size_t>(hit.box)].surface) &&
                            unit(rng) < kFoliageGapFraction;
           ++through) {
        const double entered_m = hit.range_m + 1e-3;
        RayHit beyond;
        solid = caster_.cast(origin + entered_m * d_map, d_map, limit_m - entered_m, beyond);
        if (solid) hit = beyond, hit.range_m += entered_m;
      }
      float reflectivity = solid ? caster_.boxes()[static_cast<std::size_t>(hit.box)].reflectivity : 0.0f;
      for (const PreparedBox& hull : hulls) {
        RayHit on_hull;
        if (hull.intersect(origin, d_map, solid ? hit.range_m : limit_m, on_hull)) {
          hit = on_hull, solid = true;
          reflectivity = kHullReflectivity;
        }
      }
      double range = solid ? hit.range_m : -1.0;
      float intensity = 0.0f;
      bool water = false;
      // The water surface swallows the beam unless it is close and lucky.
      if (reaches_water && !solid && t_water < config_.water_return_max_range_m &&
          unit(rng) < waterReturnProbability(d_map.z())) {
        range = water_.rangeTo(origin, d_map, t_water, stamp_s + t_step);
        water = true;
        intensity = kWaterIntensity;
      }
      if (solid) {
        const double incidence = std::abs(hit.normal.dot(d_map));
        intensity = static_cast<float>(255.0 * reflectivity * (0.3 + 0.7 * incidence));
      }
      const double last = previous_range[laser];
      previous_range[laser] = range;
      if (unit(rng) < config_.spike_fraction) {  // spike: a return at a random range along the beam
        range = config_.min_range_m + unit(rng) * (0.5 * config_.max_range_m - config_.min_range_m);
        intensity = static_cast<float>(255.0 * unit(rng));
        ++counts.spikes;
      } else if (range > 0.0 && last > 0.0 && std::abs(range - last) > kMixedPixelJump_m &&
                 unit(rng) < config_.mixed_pixel_probability) {
        range = std::min(range, last) + unit(rng) * std::abs(range - last);  // a foreground/background blend
        ++counts.mixed_pixels;
      }
      if (range <= 0.0) continue;
      if (unit(rng) < config_.dropout_fraction || weakReturnLost(range, intensity, rng)) {
        ++counts.dropped;
        continue;
      }
      range += range_noise(rng);
      if (range < config_.min_range_m || range > config_.max_range_m) continue;
      on_return(k, laser, d_sensor, range, intensity, t_step + beam.firing_offset_s);
      ++counts.returns;
      counts.water_returns += water ? 1 : 0;
    }
  }
  return counts;
}

ScanCounts LidarModel::scan(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, io::LidarCloud& cloud) const {
  cloud.clear();
  return fire(boat, stamp_s, seed,
              [&](std::size_t, std::size_t laser, const Eigen::Vector3d& d_sensor, double range, float intensity, double t_s) {
                const Eigen::Vector3f p = (d_sensor * range).cast<float>();
                cloud.push_back({p.x(), p.y(), p.z(), intensity, beams_[laser].ring, static_cast<float>(t_s)});
              });
}

ScanCounts LidarModel::scanFirings(const BoatTrajectory& boat, double stamp_s, std::uint64_t seed, SweepFirings& firings) const {
  firings.steps = steps_;
  firings.lasers = beams_.size();
  firings.range_m.assign(steps_ * beams_.size(), 0.0f);
  firings.intensity.assign(steps_ * beams_.size(), 0);
  return fire(boat, stamp_s, seed,
              [&](std::size_t k, std::size_t laser, const Eigen::Vector3d&, double range, float intensity, double) {
                const std::size_t at = k * beams_.size() + laser;
                firings.range_m[at] = static_cast<float>(range);
                firings.intensity[at] = static_cast<std::uint8_t>(std::clamp(intensity, 0.0f, 255.0f));
              });
}

}  // namespace rivermap::sim
