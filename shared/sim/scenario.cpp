#include "shared/sim/scenario.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "shared/core/input_error.hpp"
#include "shared/geo/projection_json.hpp"
#include "shared/sim/scenario_profile.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/json_file.hpp"

#ifndef RIVERMAP_SCENARIO_DIR
#define RIVERMAP_SCENARIO_DIR "shared/sim/scenarios"
#endif

namespace rivermap::sim {

namespace {

using nlohmann::json;

// Field readers: absent keys keep the default; present keys must have the right type. Unknown keys are
// errors, so a typo in a scenario file is reported instead of silently ignored.
class Fields {
 public:
  Fields(const json& object, std::string where, std::initializer_list<const char*> allowed)
      : object_(object), where_(std::move(where)) {
    if (!object_.is_object()) throw InputError(where_ + ": expected an object");
    for (const auto& [key, value] : object_.items()) {
      bool known = false;
      for (const char* name : allowed) known = known || key == name;
      if (!known) throw InputError(where_ + ": unknown field '" + key + "'");
    }
  }
  std::string at(const char* key) const { return where_ + "." + key; }
  bool has(const char* key) const { return object_.contains(key); }
  const json& raw(const char* key) const { return object_.at(key); }

  void get(const char* key, double& out) const {
    if (!has(key)) return;
    if (!raw(key).is_number()) throw InputError(at(key) + ": expected a number");
    out = raw(key).get<double>();
  }
  void get(const char* key, int& out) const {
    if (!has(key)) return;
    if (!raw(key).is_number_integer()) throw InputError(at(key) + ": expected an integer");
    out = raw(key).get<int>();
  }
  void get(const char* key, unsigned& out) const {
    if (!has(key)) return;
    if (!raw(key).is_number_unsigned()) throw InputError(at(key) + ": expected a non-negative integer");
    out = raw(key).get<unsigned>();
  }
  void get(const char* key, long long& out) const {
    if (!has(key)) return;
    if (!raw(key).is_number_unsigned()) throw InputError(at(key) + ": expected a non-negative integer");
    out = raw(key).get<long long>();
  }
  void get(const char* key, bool& out) const {
    if (!has(key)) return;
    if (!raw(key).is_boolean()) throw InputError(at(key) + ": expected true or false");
    out = raw(key).get<bool>();
  }
  void get(const char* key, std::string& out) const {
    if (!has(key)) return;
    if (!raw(key).is_string()) throw InputError(at(key) + ": expected a string");
    out = raw(key).get<std::string>();
  }
  void get(const char* key, Range& out) const {
    if (!has(key)) return;
    const json& v = raw(key);
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() ||
        v[0].get<double>() > v[1].get<double>())
      throw InputError(at(key) + ": expected [min, max] with min <= max");
    out = {v[0].get<double>(), v[1].get<double>()};
  }
  void get(const char* key, Eigen::Vector3d& out) const {
    if (!has(key)) return;
    const json& v = raw(key);
    if (!v.is_array() || v.size() != 3) throw InputError(at(key) + ": expected [x, y, z]");
    for (int i = 0; i < 3; ++i) {
      if (!v[static_cast<size_t>(i)].is_number()) throw InputError(at(key) + ": expected numbers");
      out[i] = v[static_cast<size_t>(i)].get<double>();
    }
  }
  template <typename T, typename Parse>
  void getList(const char* key, std::vector<T>& out, Parse parse) const {
    if (!has(key)) return;
    if (!raw(key).is_array()) throw InputError(at(key) + ": expected a list");
    out.clear();
    for (size_t i = 0; i < raw(key).size(); ++i) out.push_back(parse(raw(key)[i], at(key) + "[" + std::to_string(i) + "]"));
  }

 private:
  const json& object_;
  std::string where_;
};

void requirePositive(double value, const std::string& where) {
  if (!(value > 0.0)) throw InputError(where + ": must be positive, got " + std::to_string(value));
}

ReachConfig parseReach(const json& j, const std::string& where) {
  const Fields f(j, where, {"name", "control_points_m", "joins", "width_m", "wall_height_m"});
  ReachConfig r;
  f.get("name", r.name);
  f.get("joins", r.joins);
  f.get("width_m", r.width_m);
  f.get("wall_height_m", r.wall_height_m);
  if (r.name.empty()) throw InputError(f.at("name") + ": required");
  f.getList("control_points_m", r.control_points_m, [](const json& p, const std::string& w) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw InputError(w + ": expected [x, y]");
    return Eigen::Vector2d(p[0].get<double>(), p[1].get<double>());
  });
  if (r.control_points_m.size() < 2) throw InputError(f.at("control_points_m") + ": needs at least 2 points");
  if (r.width_m[0] < 5.0) throw InputError(f.at("width_m") + ": a river narrower than 5 m is not navigable");
  return r;
}

BridgeConfig parseBridge(const json& j, const std::string& where) {
  const Fields f(j, where, {"reach", "s_m", "deck_width_m", "clearance_m", "river_piers"});
  BridgeConfig b;
  f.get("reach", b.reach);
  f.get("s_m", b.s_m);
  f.get("deck_width_m", b.deck_width_m);
  f.get("clearance_m", b.clearance_m);
  f.get("river_piers", b.river_piers);
  requirePositive(b.deck_width_m, f.at("deck_width_m"));
  requirePositive(b.clearance_m, f.at("clearance_m"));
  return b;
}

ExpresswayConfig parseExpressway(const json& j, const std::string& where) {
  const Fields f(j, where, {"reach", "s_begin_m", "s_end_m", "deck_width_m", "clearance_m", "pillar_spacing_m"});
  ExpresswayConfig e;
  f.get("reach", e.reach);
  f.get("s_begin_m", e.s_begin_m);
  f.get("s_end_m", e.s_end_m);
  f.get("deck_width_m", e.deck_width_m);
  f.get("clearance_m", e.clearance_m);
  f.get("pillar_spacing_m", e.pillar_spacing_m);
  if (e.s_end_m <= e.s_begin_m) throw InputError(f.at("s_end_m") + ": must be after s_begin_m");
  requirePositive(e.pillar_spacing_m, f.at("pillar_spacing_m"));
  return e;
}

SpanConfig parseSpan(const json& j, const std::string& where) {
  const Fields f(j, where, {"reach", "s_begin_m", "s_end_m", "bare"});
  SpanConfig s;
  f.get("reach", s.reach);
  f.get("s_begin_m", s.s_begin_m);
  f.get("s_end_m", s.s_end_m);
  f.get("bare", s.bare);
  if (s.s_end_m <= s.s_begin_m) throw InputError(f.at("s_end_m") + ": must be after s_begin_m");
  return s;
}

WorldConfig parseWorld(const json& j, const std::string& where, WorldConfig w) {
  const Fields f(j, where, {"reaches", "bridges", "expressways", "monotonous", "feature_spacing_m",
                            "moored_boat_probability", "building_height_m", "building_length_m", "building_gap_m",
                            "building_setback_m", "tree_stretch_probability", "railing_stretch_probability",
                            "people_per_km"});
  f.getList("reaches", w.reaches, parseReach);
  f.getList("bridges", w.bridges, parseBridge);
  f.getList("expressways", w.expressways, parseExpressway);
  f.getList("monotonous", w.monotonous, parseSpan);
  f.get("feature_spacing_m", w.feature_spacing_m);
  f.get("moored_boat_probability", w.moored_boat_probability);
  f.get("building_height_m", w.building_height_m);
  f.get("building_length_m", w.building_length_m);
  f.get("building_gap_m", w.building_gap_m);
  f.get("building_setback_m", w.building_setback_m);
  f.get("tree_stretch_probability", w.tree_stretch_probability);
  f.get("railing_stretch_probability", w.railing_stretch_probability);
  f.get("people_per_km", w.people_per_km);
  for (const char* key : {"tree_stretch_probability", "railing_stretch_probability"})
    if (f.has(key) && (f.raw(key).get<double>() < 0.0 || f.raw(key).get<double>() > 1.0))
      throw InputError(f.at(key) + ": must be in [0, 1]");
  if (w.people_per_km < 0.0 || w.people_per_km > 1000.0) throw InputError(f.at("people_per_km") + ": must be in [0, 1000]");
  if (w.reaches.empty()) throw InputError(f.at("reaches") + ": at least one reach is required");
  requirePositive(w.feature_spacing_m[0], f.at("feature_spacing_m"));
  return w;
}

StopConfig parseStop(const json& j, const std::string& where) {
  const Fields f(j, where, {"at_fraction", "duration_s", "turn_deg"});
  StopConfig s;
  f.get("at_fraction", s.at_fraction);
  f.get("duration_s", s.duration_s);
  f.get("turn_deg", s.turn_deg);
  if (s.at_fraction <= 0.0 || s.at_fraction >= 1.0) throw InputError(f.at("at_fraction") + ": must be in (0, 1)");
  requirePositive(s.duration_s, f.at("duration_s"));
  return s;
}

VesselConfig parseVessel(const json& j, const std::string& where) {
  const Fields f(j, where, {"reach", "from_s_m", "to_s_m", "speed_mps", "depart_s", "lateral_m", "length_m", "beam_m",
                            "height_m"});
  VesselConfig v;
  f.get("reach", v.reach);
  f.get("from_s_m", v.from_s_m);
  f.get("to_s_m", v.to_s_m);
  f.get("speed_mps", v.speed_mps);
  f.get("depart_s", v.depart_s);
  f.get("lateral_m", v.lateral_m);
  f.get("length_m", v.length_m);
  f.get("beam_m", v.beam_m);
  f.get("height_m", v.height_m);
  if (v.reach.empty()) throw InputError(f.at("reach") + ": required");
  if (v.speed_mps < 0.0 || v.speed_mps > 15.0) throw InputError(f.at("speed_mps") + ": must be in [0, 15]");
  if (v.depart_s < 0.0) throw InputError(f.at("depart_s") + ": must not be negative");
  requirePositive(v.length_m, f.at("length_m"));
  requirePositive(v.beam_m, f.at("beam_m"));
  requirePositive(v.height_m, f.at("height_m"));
  return v;
}

RouteLeg parseLeg(const json& j, const std::string& where) {
  const Fields f(j, where, {"reach", "from_s_m", "to_s_m"});
  RouteLeg leg;
  f.get("reach", leg.reach);
  f.get("from_s_m", leg.from_s_m);
  f.get("to_s_m", leg.to_s_m);
  return leg;
}

PassConfig parsePass(const json& j, const std::string& where, PassConfig p) {
  const Fields f(j, where, {"name", "start_utc", "direction", "route", "water_level_m", "stops", "speed_kn",
                            "start_speed_kn", "rest_s", "acceleration_mps2", "braking_mps2", "crab_deg",
                            "wave_roll_deg", "wave_pitch_deg", "wave_period_s", "water_wave_height_m",
                            "water_returns", "vessels", "lateral_wander_fraction",
                            "moored_boats_moved_fraction", "moored_boats_removed_fraction", "scene_as"});
  f.get("name", p.name);
  f.get("start_utc", p.start_utc);
  f.get("direction", p.direction);
  f.getList("route", p.route, parseLeg);
  f.get("water_level_m", p.water_level_m);
  f.getList("stops", p.stops, parseStop);
  f.get("speed_kn", p.speed_kn);
  f.get("start_speed_kn", p.start_speed_kn);
  f.get("rest_s", p.rest_s);
  f.get("acceleration_mps2", p.acceleration_mps2);
  f.get("braking_mps2", p.braking_mps2);
  f.get("crab_deg", p.crab_deg);
  f.get("wave_roll_deg", p.wave_roll_deg);
  f.get("wave_pitch_deg", p.wave_pitch_deg);
  f.get("wave_period_s", p.wave_period_s);
  f.get("water_wave_height_m", p.water_wave_height_m);
  f.get("water_returns", p.water_returns);
  f.getList("vessels", p.vessels, parseVessel);
  if (p.water_wave_height_m < 0.0 || p.water_wave_height_m > 2.0)
    throw InputError(f.at("water_wave_height_m") + ": must be in [0, 2] (a river, not the sea)");
  f.get("lateral_wander_fraction", p.lateral_wander_fraction);
  f.get("moored_boats_moved_fraction", p.moored_boats_moved_fraction);
  f.get("moored_boats_removed_fraction", p.moored_boats_removed_fraction);
  f.get("scene_as", p.scene_as);
  if (p.name.empty()) throw InputError(f.at("name") + ": required");
  if (p.route.empty()) throw InputError(f.at("route") + ": at least one leg is required");
  requirePositive(p.speed_kn[0], f.at("speed_kn"));
  requirePositive(p.acceleration_mps2, f.at("acceleration_mps2"));
  requirePositive(p.braking_mps2, f.at("braking_mps2"));
  if (p.rest_s < 0.0) throw InputError(f.at("rest_s") + ": must not be negative, got " + std::to_string(p.rest_s));
  if (p.rest_s > 0.0 && p.start_speed_kn != 0.0)
    throw InputError(f.at("rest_s") + ": a rest before leaving needs start_speed_kn 0 (from rest)");
  if (std::max(std::abs(p.crab_deg[0]), std::abs(p.crab_deg[1])) > 30.0)
    throw InputError(f.at("crab_deg") + ": more than 30 deg of crab is not sailing");
  if (p.wave_roll_deg < 0.0 || p.wave_roll_deg > 15.0 || p.wave_pitch_deg < 0.0 || p.wave_pitch_deg > 15.0)
    throw InputError(where + ": wave_roll_deg and wave_pitch_deg must be in [0, 15]");
  requirePositive(p.wave_period_s[0], f.at("wave_period_s"));
  return p;
}

Extrinsics parseExtrinsics(const json& j, const std::string& where) {
  const Fields f(j, where, {"translation_m", "rpy_deg"});
  Extrinsics e;
  f.get("translation_m", e.translation_m);
  f.get("rpy_deg", e.rpy_deg);
  return e;
}

LidarConfig parseLidar(const json& j, const std::string& where, LidarConfig l) {
  const Fields f(j, where, {"name", "model", "enabled", "T_body_sensor", "rate_hz", "azimuth_step_deg", "max_range_m",
                            "min_range_m", "range_noise_m", "dropout_fraction", "spike_fraction",
                            "mixed_pixel_probability", "water_return_probability", "water_return_max_range_m",
                            "water_grazing_falloff", "range_dropout_fraction", "mounting_error_deg",
                            "mounting_error_m"});
  f.get("name", l.name);
  f.get("model", l.model);
  f.get("enabled", l.enabled);
  if (f.has("T_body_sensor")) l.T_body_sensor = parseExtrinsics(f.raw("T_body_sensor"), f.at("T_body_sensor"));
  f.get("rate_hz", l.rate_hz);
  f.get("azimuth_step_deg", l.azimuth_step_deg);
  f.get("max_range_m", l.max_range_m);
  f.get("min_range_m", l.min_range_m);
  f.get("range_noise_m", l.range_noise_m);
  f.get("dropout_fraction", l.dropout_fraction);
  f.get("spike_fraction", l.spike_fraction);
  f.get("mixed_pixel_probability", l.mixed_pixel_probability);
  f.get("water_return_probability", l.water_return_probability);
  f.get("water_return_max_range_m", l.water_return_max_range_m);
  f.get("water_grazing_falloff", l.water_grazing_falloff);
  f.get("range_dropout_fraction", l.range_dropout_fraction);
  if (l.range_dropout_fraction < 0.0 || l.range_dropout_fraction > 1.0)
    throw InputError(f.at("range_dropout_fraction") + ": must be in [0, 1]");
  f.get("mounting_error_deg", l.mounting_error_deg);
  f.get("mounting_error_m", l.mounting_error_m);
  if (l.mounting_error_deg < 0.0 || l.mounting_error_deg > 10.0 || l.mounting_error_m < 0.0 || l.mounting_error_m > 1.0)
    throw InputError(where + ": mounting_error_deg must be in [0, 10] and mounting_error_m in [0, 1]");
  if (l.model != "VLP-32C" && l.model != "VLP-16" && l.model != "HDL-32E")
    throw InputError(f.at("model") + ": unknown model '" + l.model + "' (VLP-32C, VLP-16 or HDL-32E)");
  if (l.name.empty()) throw InputError(f.at("name") + ": required");
  requirePositive(l.rate_hz, f.at("rate_hz"));
  if (l.azimuth_step_deg < 0.0) throw InputError(f.at("azimuth_step_deg") + ": must not be negative (0: the sensor's own)");
  return l;
}

/// The receiver's behaviour beyond its noise: multipath, the FLOAT bias, wrong re-fixes, the reported sigma,
/// the clock offset and a cold start.
void parseGnssBehaviour(const Fields& f, GnssConfig& g) {
  f.get("multipath_sigma_fix_m", g.multipath_sigma_fix_m);
  f.get("multipath_sigma_float_m", g.multipath_sigma_float_m);
  f.get("multipath_sigma_dgps_m", g.multipath_sigma_dgps_m);
  f.get("multipath_correlation_time_s", g.multipath_correlation_time_s);
  f.get("float_bias_sigma_m", g.float_bias_sigma_m);
  f.get("float_bias_correlation_time_s", g.float_bias_correlation_time_s);
  f.get("wrong_refix_probability", g.wrong_refix_probability);
  f.get("reported_sigma_scale", g.reported_sigma_scale);
  f.get("time_offset_s", g.time_offset_s);
  f.get("cold_start_s", g.cold_start_s);
  for (const char* key : {"multipath_sigma_fix_m", "multipath_sigma_float_m", "multipath_sigma_dgps_m",
                          "float_bias_sigma_m", "cold_start_s"})
    if (f.has(key) && f.raw(key).get<double>() < 0.0) throw InputError(f.at(key) + ": must not be negative");
  requirePositive(g.multipath_correlation_time_s, f.at("multipath_correlation_time_s"));
  requirePositive(g.float_bias_correlation_time_s, f.at("float_bias_correlation_time_s"));
  if (g.wrong_refix_probability < 0.0 || g.wrong_refix_probability > 1.0)
    throw InputError(f.at("wrong_refix_probability") + ": must be in [0, 1]");
  requirePositive(g.reported_sigma_scale[0], f.at("reported_sigma_scale"));
  if (std::abs(g.time_offset_s) > 1.0) throw InputError(f.at("time_offset_s") + ": more than 1 s is not a clock offset");
}

GnssConfig parseGnss(const json& j, const std::string& where, GnssConfig g) {
  const Fields f(j, where, {"rate_hz", "T_body_antenna", "satellites", "fix_min_visible", "float_min_visible",
                            "fix_sigma_horizontal_m", "fix_sigma_vertical_m", "float_sigma_horizontal_m",
                            "float_sigma_vertical_m", "dgps_sigma_horizontal_m", "dgps_sigma_vertical_m",
                            "correlation_time_s", "refix_delay_s", "wrong_fix_per_hour", "wrong_fix_offset_m",
                            "wrong_fix_duration_s", "multipath_sigma_fix_m", "multipath_sigma_float_m",
                            "multipath_sigma_dgps_m", "multipath_correlation_time_s", "float_bias_sigma_m",
                            "float_bias_correlation_time_s", "wrong_refix_probability", "reported_sigma_scale",
                            "time_offset_s", "cold_start_s"});
  f.get("rate_hz", g.rate_hz);
  if (f.has("T_body_antenna")) g.T_body_antenna = parseExtrinsics(f.raw("T_body_antenna"), f.at("T_body_antenna"));
  f.get("satellites", g.satellites);
  f.get("fix_min_visible", g.fix_min_visible);
  f.get("float_min_visible", g.float_min_visible);
  f.get("fix_sigma_horizontal_m", g.fix_sigma_horizontal_m);
  f.get("fix_sigma_vertical_m", g.fix_sigma_vertical_m);
  f.get("float_sigma_horizontal_m", g.float_sigma_horizontal_m);
  f.get("float_sigma_vertical_m", g.float_sigma_vertical_m);
  f.get("dgps_sigma_horizontal_m", g.dgps_sigma_horizontal_m);
  f.get("dgps_sigma_vertical_m", g.dgps_sigma_vertical_m);
  f.get("correlation_time_s", g.correlation_time_s);
  f.get("refix_delay_s", g.refix_delay_s);
  f.get("wrong_fix_per_hour", g.wrong_fix_per_hour);
  f.get("wrong_fix_offset_m", g.wrong_fix_offset_m);
  f.get("wrong_fix_duration_s", g.wrong_fix_duration_s);
  parseGnssBehaviour(f, g);
  requirePositive(g.rate_hz, f.at("rate_hz"));
  requirePositive(g.correlation_time_s, f.at("correlation_time_s"));
  if (g.float_min_visible < 6 || g.float_min_visible > g.fix_min_visible || g.fix_min_visible > g.satellites)
    throw InputError(f.at("satellites") + ": need 6 <= float_min_visible <= fix_min_visible <= satellites");
  return g;
}

}  // namespace

Eigen::Isometry3d Extrinsics::transform() const {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy_deg.z() * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy_deg.y() * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy_deg.x() * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = translation_m;
  return T;
}

ScenarioConfig parseScenarioJson(const std::string& text, const std::string& where, const std::string& profile_override) {
  const json root = io::parseJson(text, where);
  const Fields f(root, where, {"name", "seed", "world_seed", "profile", "projection", "world", "passes", "lidars",
                                "gnss", "description"});
  ScenarioConfig s;
  f.get("profile", s.profile);
  if (!profile_override.empty()) s.profile = profile_override;
  const ScenarioProfile profile = scenarioProfile(s.profile, f.at("profile"));
  s.gnss = profile.gnss;
  f.get("name", s.name);
  f.get("seed", s.seed);
  f.get("world_seed", s.world_seed);
  if (s.world_seed > 0xffffffffLL) throw InputError(f.at("world_seed") + ": must fit in 32 bits");
  if (f.has("projection")) s.projection = geo::projectionSpecFromJson(f.raw("projection"), f.at("projection"));
  if (!f.has("world")) throw InputError(f.at("world") + ": required");
  s.world = parseWorld(f.raw("world"), f.at("world"), profile.world);
  f.getList("passes", s.passes,
            [&profile](const json& j, const std::string& at) { return parsePass(j, at, profile.pass); });
  f.getList("lidars", s.lidars,
            [&profile](const json& j, const std::string& at) { return parseLidar(j, at, profile.lidar); });
  if (f.has("gnss")) s.gnss = parseGnss(f.raw("gnss"), f.at("gnss"), profile.gnss);
  if (s.passes.empty()) throw InputError(f.at("passes") + ": at least one pass is required");
  if (s.passes.size() > 32) throw InputError(f.at("passes") + ": at most 32 passes (one bit each in the world's pass masks)");
  const auto requireUnique = [&](const std::vector<std::string>& names, const std::string& what) {
    for (size_t i = 0; i < names.size(); ++i)
      for (size_t j = i + 1; j < names.size(); ++j)
        if (names[i] == names[j]) throw InputError(where + ": two " + what + " are named '" + names[i] + "'");
  };
  std::vector<std::string> names;
  for (const auto& p : s.passes) names.push_back(p.name);
  requireUnique(names, "passes");
  for (size_t i = 0; i < s.passes.size(); ++i) {
    const std::string& as = s.passes[i].scene_as;
    if (!as.empty() && std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), as) == names.begin() + static_cast<std::ptrdiff_t>(i))
      throw InputError(where + ": passes[" + std::to_string(i) + "].scene_as: '" + as + "' is not an earlier pass");
  }
  names.clear();
  for (const auto& l : s.lidars) names.push_back(l.name);
  requireUnique(names, "lidars");
  names.clear();
  for (const auto& r : s.world.reaches) names.push_back(r.name);
  requireUnique(names, "reaches");
  for (const auto& pass : s.passes)
    for (const auto& leg : pass.route) {
      bool known = false;
      for (const auto& reach : s.world.reaches) known = known || reach.name == leg.reach;
      if (!known) throw InputError(where + ": pass '" + pass.name + "' routes through unknown reach '" + leg.reach + "'");
    }
  return s;
}

std::filesystem::path scenarioDirectory() { return RIVERMAP_SCENARIO_DIR; }

ScenarioConfig loadScenario(const std::string& name_or_path, const std::string& profile) {
  // A file of that name, else a named scenario (a folder of the same name, e.g. an earlier run's output, is
  // not a scenario file).
  std::filesystem::path path(name_or_path);
  if (!std::filesystem::is_regular_file(path) && path.extension().empty())
    path = scenarioDirectory() / (name_or_path + ".json");
  if (!std::filesystem::is_regular_file(path))
    throw InputError("scenario '" + name_or_path + "': no such file, and no named scenario in " +
                     scenarioDirectory().string());
  ScenarioConfig scenario = parseScenarioJson(io::readFile(path), path.string(), profile);
  if (scenario.name.empty()) scenario.name = path.stem().string();
  return scenario;
}

}  // namespace rivermap::sim
