#pragma once
// A scenario: the world, the passes, the sensors and the noise of one simulation, with defaults and units.
// Loaded from JSON (docs/scenario-format.md); the named scenarios live in shared/sim/scenarios/.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/geo/map_projection.hpp"

namespace rivermap::sim {

using Range = std::array<double, 2>;  ///< [min, max]

struct ReachConfig {
  std::string name;
  std::vector<Eigen::Vector2d> control_points_m;  ///< map xy; a spline passes through them
  std::string joins;           ///< reach whose centreline this one's first control point is snapped to
  Range width_m{18.0, 30.0};   ///< river width, varies smoothly along the reach
  Range wall_height_m{3.0, 4.0};  ///< revetment top above the survey water level
};

struct BridgeConfig {
  std::string reach;
  double s_m = 0.0;             ///< position of the deck centre along the reach
  double deck_width_m = 12.0;   ///< along the river (8-40 m)
  double clearance_m = 5.0;     ///< deck underside above the survey water level (4-6 m)
  bool river_piers = true;      ///< piers in the water when the river is wide enough
};

struct ExpresswayConfig {
  std::string reach;
  double s_begin_m = 0.0, s_end_m = 0.0;
  double deck_width_m = 16.0;
  double clearance_m = 8.0;
  double pillar_spacing_m = 30.0;
};

struct SpanConfig {
  std::string reach;
  double s_begin_m = 0.0, s_end_m = 0.0;
  bool bare = false;  ///< monotonous spans: no buildings behind the walls either (the along-river axis unseen)
};

struct WorldConfig {
  std::vector<ReachConfig> reaches;
  std::vector<BridgeConfig> bridges;
  std::vector<ExpresswayConfig> expressways;
  std::vector<SpanConfig> monotonous;     ///< both banks featureless (>= 80 m for degeneracy tests)
  Range feature_spacing_m{6.0, 40.0};     ///< bank feature spacing, drawn per 60 m stretch (density varies)
  double moored_boat_probability = 0.15;  ///< chance that a feature slot is a moored boat
  Range building_height_m{6.0, 45.0};
  Range building_length_m{10.0, 35.0};
  Range building_gap_m{0.0, 14.0};
  Range building_setback_m{2.0, 10.0};    ///< from the wall to the facade
  // On the bank tops (0 = none; the "river" profile sets them). Per 60 m stretch of bank, outside
  // monotonous spans and bridges:
  double tree_stretch_probability = 0.0;     ///< chance of a row of trees (canopies over the wall top)
  double railing_stretch_probability = 0.0;  ///< chance of a railing along the wall top
  double people_per_km = 0.0;                ///< people standing on the bank top, each there on some passes
};

struct StopConfig {
  double at_fraction = 0.5;  ///< of the route length
  double duration_s = 10.0;
  double turn_deg = 0.0;     ///< slow turn on the spot while stopped (and back)
};

struct RouteLeg {
  std::string reach;
  double from_s_m = 0.0, to_s_m = 0.0;  ///< to < from runs against the reach direction
};

/// Another vessel sailing during a pass (moving_vessels.hpp).
struct VesselConfig {
  std::string reach;
  double from_s_m = 0.0, to_s_m = 0.0;  ///< to < from sails against the reach's direction
  double speed_mps = 3.0;
  double depart_s = 0.0;   ///< after the pass's first sample
  double lateral_m = 0.0;  ///< left of the centreline, looking along the reach
  double length_m = 20.0, beam_m = 5.0, height_m = 2.5;  ///< hull above the water (draft 0.3 m below it)
};

struct PassConfig {
  std::string name;                    ///< "survey", "navigation"
  std::string start_utc;               ///< ISO 8601, e.g. "2023-05-12T03:00:00Z"
  std::string direction;               ///< "upstream" / "downstream", recorded in the manifest
  std::vector<RouteLeg> route;
  double water_level_m = 0.0;          ///< map-frame height of the water surface
  std::vector<StopConfig> stops;
  Range speed_kn{4.6, 5.4};
  /// Speed at the first sample [kn]: negative = already under way at the cruise speed; 0 = from rest.
  double start_speed_kn = -1.0;
  double rest_s = 0.0;                 ///< standing still before leaving (e.g. at a pontoon) [s]
  double acceleration_mps2 = 0.15;     ///< the fastest speed-up [m/s^2]
  double braking_mps2 = 0.25;          ///< the fastest slow-down (also into stops) [m/s^2]
  /// Heading minus course over ground (a current or wind across the boat) [deg]: varies slowly (periods of
  /// 40-120 s) within the range; [0, 0] = the bow points along the course (but for the small yaw wiggle).
  Range crab_deg{0.0, 0.0};
  /// Roll and pitch from short waves and wakes, on top of the slow swell: amplitudes [deg] (0 = none) and
  /// the range their periods are drawn from [s]; they swell and fade over 35-55 s.
  double wave_roll_deg = 0.0, wave_pitch_deg = 0.0;
  Range wave_period_s{2.0, 6.0};
  double water_wave_height_m = 0.0;  ///< crest to trough of the waves the LiDARs see (water_surface.hpp)
  bool water_returns = true;         ///< false: a mirror-calm day, the water returns nothing
  std::vector<VesselConfig> vessels;  ///< other vessels moving during the pass
  double lateral_wander_fraction = 0.12;  ///< of the river width, amplitude of the side-to-side drift
  double moored_boats_moved_fraction = 0.0;
  double moored_boats_removed_fraction = 0.0;
  /// An earlier pass whose scene this one sees: its moored boats and people where that pass has them (the
  /// next day, nothing moved), drawing nothing of its own, so the world is as without this pass. Empty: own.
  std::string scene_as;
};

struct Extrinsics {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  ///< roll, pitch, yaw (applied z-y-x)
  Eigen::Isometry3d transform() const;
};

struct LidarConfig {
  std::string name;            ///< folder name, e.g. "vlp32c"
  std::string model;           ///< "VLP-32C", "VLP-16" or "HDL-32E"
  bool enabled = true;
  Extrinsics T_body_sensor;
  double rate_hz = 10.0;
  /// Rotor step between firing sequences; 0 = the sensor's own (its sequence time at rate_hz: 0.199 deg for
  /// the VLP-16 and VLP-32C at 10 Hz, 0.166 deg for the HDL-32E), so a capture of it decodes as the real one.
  double azimuth_step_deg = 0.0;
  double max_range_m = 200.0;
  double min_range_m = 1.0;
  double range_noise_m = 0.03;       ///< 1-sigma
  double dropout_fraction = 0.01;    ///< returns lost at random
  /// Weak returns lost: far, dark or oblique ones; this fraction for a 0.35-reflectance wall face on at
  /// max_range_m, scaled by (range / max range)^2 * 0.35 / reflectance (at most 1).
  double range_dropout_fraction = 0.0;
  double spike_fraction = 0.001;     ///< returns at a random range along the beam
  double mixed_pixel_probability = 0.3;  ///< at a range jump > 0.5 m, chance of a point between the two
  double water_return_probability = 0.03;
  double water_return_max_range_m = 12.0;
  /// Water returns fewer at grazing angles: water_return_probability for rays 30 deg or more below the
  /// horizon, falling with the square of the steepness below that.
  bool water_grazing_falloff = false;
  /// The true mount differs from T_body_sensor by a calibration error (mounting_error.hpp): a rotation of this
  /// many degrees about a random axis and a shift of this many metres, fixed for the sensor on its boat.
  double mounting_error_deg = 0.0, mounting_error_m = 0.0;
};

struct GnssConfig {
  double rate_hz = 5.0;
  Extrinsics T_body_antenna;
  int satellites = 24;                 ///< constellation size (GPS, QZSS, Galileo, BeiDou in view)
  int fix_min_visible = 11;            ///< at or above: RTK FIX possible
  int float_min_visible = 7;           ///< at or above: FLOAT; below: DGPS down to 6, single down to 4, then none
  double fix_sigma_horizontal_m = 0.021;  ///< per axis (RMSE_xy = sqrt(2) sigma ~ 3 cm, as PPP-RTK)
  double fix_sigma_vertical_m = 0.07;
  double float_sigma_horizontal_m = 0.25, float_sigma_vertical_m = 0.45;
  double dgps_sigma_horizontal_m = 0.7, dgps_sigma_vertical_m = 1.2;
  double correlation_time_s = 1.0;     ///< first-order Gauss-Markov noise
  double refix_delay_s = 4.0;          ///< continuous good sky needed before FIX again
  double wrong_fix_per_hour = 4.0;     ///< rate of wrong-FIX jumps in open sky
  Range wrong_fix_offset_m{0.3, 1.2};
  Range wrong_fix_duration_s{2.0, 6.0};
  // Receivers as they behave (gnss_errors.hpp). Off (0, [1, 1]) by default; the "river" profile sets them.
  double multipath_sigma_fix_m = 0.0;     ///< per horizontal axis where the sky is most blocked (vertical 1.5x)
  double multipath_sigma_float_m = 0.0;
  double multipath_sigma_dgps_m = 0.0;    ///< single-point: twice this
  double multipath_correlation_time_s = 8.0;
  double float_bias_sigma_m = 0.0;        ///< the slowly wandering FLOAT bias, per horizontal axis (vertical 1.5x)
  double float_bias_correlation_time_s = 60.0;
  double wrong_refix_probability = 0.0;   ///< chance that a re-fix resolves the wrong integers
  Range reported_sigma_scale{1.0, 1.0};   ///< GST sigma / true sigma, log-uniform, redrawn every 20-60 s
  double time_offset_s = 0.0;             ///< receiver clock minus LiDAR clock: a fix stamped t is the antenna at t - offset
  double cold_start_s = 0.0;              ///< receiver switched on with the pass: no FIX before this [s]
};

struct ScenarioConfig {
  std::string name;
  unsigned seed = 1;            ///< the sampling: motion, GNSS and LiDAR noise of every pass
  long long world_seed = -1;    ///< the world's layout of features (buildings, boats, trees); < 0 = `seed`
  std::string profile = "easy";  ///< the defaults of the sensor and world models (scenario_profile.hpp)
  geo::ProjectionSpec projection;
  WorldConfig world;
  std::vector<PassConfig> passes;
  std::vector<LidarConfig> lidars;
  GnssConfig gnss;

  unsigned worldSeed() const { return world_seed < 0 ? seed : static_cast<unsigned>(world_seed); }
};

/// Loads a scenario by name ("tiny", "demo": files in the scenario folder) or by path to a JSON file.
/// `profile`, when not empty, replaces the file's "profile" (the defaults its own fields then override).
/// Throws InputError naming the file and the offending field.
ScenarioConfig loadScenario(const std::string& name_or_path, const std::string& profile = {});
ScenarioConfig parseScenarioJson(const std::string& text, const std::string& where, const std::string& profile = {});
std::filesystem::path scenarioDirectory();

}  // namespace rivermap::sim
