#include "shared/sim/scenario_profile.hpp"

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {

GnssConfig riverReceiver() {
  GnssConfig g;
  // Multipath where the sky is most blocked: decimetres in FIX at 2-3 sigma, metres for DGPS.
  g.multipath_sigma_fix_m = 0.03;
  g.multipath_sigma_float_m = 0.2;
  g.multipath_sigma_dgps_m = 1.5;
  g.multipath_correlation_time_s = 8.0;
  // FLOAT: little white noise on a bias that wanders over a minute.
  g.float_sigma_horizontal_m = 0.08;
  g.float_sigma_vertical_m = 0.15;
  g.float_bias_sigma_m = 0.25;
  g.float_bias_correlation_time_s = 60.0;
  g.wrong_refix_probability = 0.05;
  g.reported_sigma_scale = {0.5, 2.0};
  g.time_offset_s = 0.005;
  return g;
}

/// A boat in a city river: wakes of passing vessels and short wind waves (periods of 2-6 s), a current or wind
/// across it that makes it crab.
PassConfig riverBoat() {
  PassConfig p;
  p.wave_roll_deg = 1.5;
  p.wave_pitch_deg = 0.8;
  p.wave_period_s = {2.0, 6.0};
  p.crab_deg = {-3.0, 3.0};
  p.water_wave_height_m = 0.15;
  return p;
}

/// A LiDAR calibrated with care is still off by about this much.
LidarConfig riverLidar() {
  LidarConfig l;
  l.mounting_error_deg = 0.2;
  l.mounting_error_m = 0.02;
  l.water_grazing_falloff = true;
  l.range_dropout_fraction = 0.5;
  return l;
}

/// A city river's banks: rows of trees over some wall tops, railings along many, people walking.
WorldConfig riverBanks() {
  WorldConfig w;
  w.tree_stretch_probability = 0.35;
  w.railing_stretch_probability = 0.5;
  w.people_per_km = 15.0;
  return w;
}

}  // namespace

ScenarioProfile scenarioProfile(const std::string& name, const std::string& where) {
  ScenarioProfile profile;
  if (name == "easy") return profile;
  if (name == "river") {
    profile.gnss = riverReceiver();
    profile.pass = riverBoat();
    profile.lidar = riverLidar();
    profile.world = riverBanks();
    return profile;
  }
  throw InputError(where + ": unknown profile '" + name + "' (easy or river)");
}

}  // namespace rivermap::sim
