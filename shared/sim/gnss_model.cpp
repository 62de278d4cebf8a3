#include "shared/sim/gnss_model.hpp"

#include <cmath>
#include <random>

namespace rivermap::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSkyRayLength_m = 400.0;

struct KindSigma {
  double horizontal_m, vertical_m;
};

KindSigma sigmaOf(const GnssConfig& c, nmea::SolutionKind kind) {
  switch (kind) {
    case nmea::SolutionKind::kRtkFixed: return {c.fix_sigma_horizontal_m, c.fix_sigma_vertical_m};
    case nmea::SolutionKind::kRtkFloat: return {c.float_sigma_horizontal_m, c.float_sigma_vertical_m};
    case nmea::SolutionKind::kSingle: return {2.0 * c.dgps_sigma_horizontal_m, 2.0 * c.dgps_sigma_vertical_m};
    default: return {c.dgps_sigma_horizontal_m, c.dgps_sigma_vertical_m};
  }
}

}  // namespace

GnssModel::GnssModel(const GnssConfig& config, const RayCaster& caster, const geo::MapProjection& projection,
                     unsigned seed)
    : config_(config), caster_(caster), projection_(projection), seed_(seed) {
  // A fixed constellation for the pass (satellites move ~3 deg in ten minutes): uniform in azimuth, more of
  // them at middle elevations, between 12 and 85 deg.
  std::mt19937_64 rng(seed * 31u + 5u);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < config_.satellites; ++i) {
    const double azimuth = 2.0 * M_PI * (i + 0.6 * unit(rng)) / config_.satellites;
    const double elevation = std::asin(std::sin(12.0 * kDeg) + unit(rng) * (std::sin(85.0 * kDeg) - std::sin(12.0 * kDeg)));
    satellite_directions_.emplace_back(std::cos(elevation) * std::sin(azimuth), std::cos(elevation) * std::cos(azimuth),
                                       std::sin(elevation));
  }
}

bool GnssModel::deckOverhead(const Eigen::Vector3d& p_map) const {
  RayHit hit;
  return caster_.cast(p_map, Eigen::Vector3d::UnitZ(), 40.0, hit) &&
         isDeck(caster_.boxes()[static_cast<size_t>(hit.box)].surface);
}

int GnssModel::visibleSatellites(const Eigen::Vector3d& p_map) const {
  int visible = 0;
  RayHit hit;
  for (const auto& direction : satellite_directions_) visible += caster_.cast(p_map, direction, kSkyRayLength_m, hit) ? 0 : 1;
  return visible;
}

void GnssModel::run(const BoatTrajectory& boat, std::vector<nmea::GnssFix>& fixes, std::vector<GnssEpochTruth>& truth) {
  std::mt19937_64 rng(seed_);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Isometry3d T_body_antenna = config_.T_body_antenna.transform();
  const double dt = 1.0 / config_.rate_hz;
  const double phi = std::exp(-dt / config_.correlation_time_s);
  const double drive = std::sqrt(1.0 - phi * phi);
  Eigen::Vector3d unit_error(normal(rng), normal(rng), normal(rng));  // stationary from the first epoch
  double good_sky_s = config_.refix_delay_s;                          // converged at the start of the pass
  double wrong_fix_left_s = 0.0;
  Eigen::Vector3d wrong_offset = Eigen::Vector3d::Zero();

  fixes.clear();
  truth.clear();
  // Epochs on whole multiples of the period, as receivers output them.
  const double first_epoch = std::ceil(boat.startStamp() * config_.rate_hz);
  for (double k = first_epoch; k / config_.rate_hz <= boat.endStamp(); k += 1.0) {
    const double t = k / config_.rate_hz;
    const Eigen::Isometry3d T_map_body = boat.T_map_body(t);
    GnssEpochTruth epoch;
    epoch.stamp_s = t;
    epoch.p_map_antenna = T_map_body * T_body_antenna.translation();
    epoch.deck_overhead = deckOverhead(epoch.p_map_antenna);
    epoch.visible_satellites = epoch.deck_overhead ? 0 : visibleSatellites(epoch.p_map_antenna);
    const int n = epoch.visible_satellites;
    nmea::SolutionKind kind = nmea::SolutionKind::kNone;
    if (n >= config_.fix_min_visible) kind = nmea::SolutionKind::kRtkFixed;
    else if (n >= config_.float_min_visible) kind = nmea::SolutionKind::kRtkFloat;
    else if (n >= 6) kind = nmea::SolutionKind::kDgps;
    else if (n >= 4) kind = nmea::SolutionKind::kSingle;
    good_sky_s = kind == nmea::SolutionKind::kRtkFixed ? good_sky_s + dt : 0.0;
    if (kind == nmea::SolutionKind::kRtkFixed && good_sky_s < config_.refix_delay_s) kind = nmea::SolutionKind::kRtkFloat;

    for (int a = 0; a < 3; ++a) unit_error[a] = phi * unit_error[a] + drive * normal(rng);
    const KindSigma sigma = sigmaOf(config_, kind);
    epoch.error_m = Eigen::Vector3d(sigma.horizontal_m * unit_error.x(), sigma.horizontal_m * unit_error.y(),
                                    sigma.vertical_m * unit_error.z());
    // Wrong FIX: the ambiguities resolve to the wrong integers, the receiver still says FIX.
    if (kind == nmea::SolutionKind::kRtkFixed && wrong_fix_left_s <= 0.0 &&
        unit(rng) < config_.wrong_fix_per_hour * dt / 3600.0) {
      const double magnitude = config_.wrong_fix_offset_m[0] + unit(rng) * (config_.wrong_fix_offset_m[1] - config_.wrong_fix_offset_m[0]);
      const double direction = 2.0 * M_PI * unit(rng);
      wrong_offset = Eigen::Vector3d(magnitude * std::cos(direction), magnitude * std::sin(direction), 0.5 * magnitude);
      wrong_fix_left_s = config_.wrong_fix_duration_s[0] + unit(rng) * (config_.wrong_fix_duration_s[1] - config_.wrong_fix_duration_s[0]);
    }
    if (wrong_fix_left_s > 0.0) {
      wrong_fix_left_s -= dt;
      if (kind == nmea::SolutionKind::kRtkFixed) epoch.error_m += wrong_offset, epoch.wrong_fix = true;
    }
    epoch.kind = kind;

    nmea::GnssFix fix;
    fix.stamp_s = t;
    fix.time_of_day_s = std::fmod(t, 86400.0);
    fix.kind = kind;
    fix.talker = "GN";
    if (kind != nmea::SolutionKind::kNone) {
      const geo::Geodetic g = projection_.toGeodetic(epoch.p_map_antenna + epoch.error_m);
      fix.latitude_deg = g.latitude_deg;
      fix.longitude_deg = g.longitude_deg;
      fix.geoid_separation_m = projection_.spec().geoid_separation_m;
      fix.altitude_msl_m = g.height_ellipsoidal_m - fix.geoid_separation_m;
      fix.satellites_used = n;
      fix.hdop = 0.5 + 10.0 / n;
      fix.dgps_age_s = 1.0;
      fix.sigma_latitude_m = sigma.horizontal_m;
      fix.sigma_longitude_m = sigma.horizontal_m;
      fix.sigma_altitude_m = sigma.vertical_m;
      fix.gst_rms_m = 1.2 * sigma.horizontal_m;
      const Eigen::Vector3d v = boat.velocity_mps(t);
      fix.speed_mps = v.head<2>().norm();
      const double course_grid = std::atan2(v.x(), v.y());  // clockwise from grid north
      fix.course_deg = std::fmod((course_grid + projection_.gridConvergence_rad(epoch.p_map_antenna)) / kDeg + 360.0, 360.0);
    }
    fixes.push_back(fix);
    truth.push_back(epoch);
  }
}

}  // namespace rivermap::sim
