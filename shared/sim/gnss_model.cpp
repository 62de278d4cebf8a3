#include "shared/sim/gnss_model.hpp"

#include <cmath>
#include <random>

namespace rivermap::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kSkyRayLength_m = 400.0;

/// The solution the receiver gets from the sky alone.
nmea::SolutionKind kindFromSky(const GnssConfig& c, int visible) {
  if (visible >= c.fix_min_visible) return nmea::SolutionKind::kRtkFixed;
  if (visible >= c.float_min_visible) return nmea::SolutionKind::kRtkFloat;
  if (visible >= 6) return nmea::SolutionKind::kDgps;
  if (visible >= 4) return nmea::SolutionKind::kSingle;
  return nmea::SolutionKind::kNone;
}

/// A receiver switched on with the pass: nothing for the first tenth of `cold_start_s`, a single-point solution
/// until three tenths, then at best FLOAT until the end of it.
nmea::SolutionKind capByColdStart(nmea::SolutionKind kind, double since_start_s, double cold_start_s) {
  if (since_start_s >= cold_start_s || kind == nmea::SolutionKind::kNone) return kind;
  if (since_start_s < 0.1 * cold_start_s) return nmea::SolutionKind::kNone;
  if (since_start_s < 0.3 * cold_start_s) return nmea::SolutionKind::kSingle;
  return kind == nmea::SolutionKind::kRtkFixed ? nmea::SolutionKind::kRtkFloat : kind;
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

nmea::GnssFix GnssModel::reportedFix(const BoatTrajectory& boat, const GnssEpochTruth& epoch, const GnssEpochError& error) const {
  nmea::GnssFix fix;
  fix.stamp_s = epoch.stamp_s;
  fix.time_of_day_s = std::fmod(epoch.stamp_s, 86400.0);
  fix.kind = epoch.kind;
  fix.talker = "GN";
  if (epoch.kind == nmea::SolutionKind::kNone) return fix;
  const geo::Geodetic g = projection_.toGeodetic(epoch.p_map_antenna + epoch.error_m);
  fix.latitude_deg = g.latitude_deg;
  fix.longitude_deg = g.longitude_deg;
  fix.geoid_separation_m = projection_.spec().geoid_separation_m;
  fix.altitude_msl_m = g.height_ellipsoidal_m - fix.geoid_separation_m;
  fix.satellites_used = epoch.visible_satellites;
  fix.hdop = 0.5 + 10.0 / epoch.visible_satellites;
  fix.dgps_age_s = 1.0;
  fix.sigma_latitude_m = error.reported_scale * error.true_sigma_horizontal_m;
  fix.sigma_longitude_m = fix.sigma_latitude_m;
  fix.sigma_altitude_m = error.reported_scale * error.true_sigma_vertical_m;
  fix.gst_rms_m = 1.2 * fix.sigma_latitude_m;
  const double measured_at = epoch.stamp_s - config_.time_offset_s;
  const Eigen::Vector3d v = boat.velocity_mps(measured_at);
  fix.speed_mps = v.head<2>().norm();
  const double course_grid = std::atan2(v.x(), v.y());  // clockwise from grid north
  fix.course_deg = std::fmod((course_grid + projection_.gridConvergence_rad(epoch.p_map_antenna)) / kDeg + 360.0, 360.0);
  return fix;
}

void GnssModel::run(const BoatTrajectory& boat, std::vector<nmea::GnssFix>& fixes, std::vector<GnssEpochTruth>& truth) {
  std::mt19937_64 rng(seed_);
  GnssErrors errors(config_, seed_, rng);
  const Eigen::Isometry3d T_body_antenna = config_.T_body_antenna.transform();
  const double dt = 1.0 / config_.rate_hz;
  double good_sky_s = config_.refix_delay_s;  // converged at the start of the pass
  nmea::SolutionKind previous_kind = nmea::SolutionKind::kRtkFixed;

  fixes.clear();
  truth.clear();
  // Epochs on whole multiples of the period, as receivers output them.
  const double first_epoch = std::ceil(boat.startStamp() * config_.rate_hz);
  for (double k = first_epoch; k / config_.rate_hz <= boat.endStamp(); k += 1.0) {
    const double t = k / config_.rate_hz;
    GnssEpochTruth epoch;
    epoch.stamp_s = t;
    epoch.p_map_antenna = boat.T_map_body(t) * T_body_antenna.translation();
    epoch.deck_overhead = deckOverhead(epoch.p_map_antenna);
    epoch.visible_satellites = epoch.deck_overhead ? 0 : visibleSatellites(epoch.p_map_antenna);
    nmea::SolutionKind kind = kindFromSky(config_, epoch.visible_satellites);
    good_sky_s = kind == nmea::SolutionKind::kRtkFixed ? good_sky_s + dt : 0.0;
    if (kind == nmea::SolutionKind::kRtkFixed && good_sky_s < config_.refix_delay_s) kind = nmea::SolutionKind::kRtkFloat;
    kind = capByColdStart(kind, t - boat.startStamp(), config_.cold_start_s);
    const bool refixed = kind == nmea::SolutionKind::kRtkFixed && previous_kind != nmea::SolutionKind::kRtkFixed;
    previous_kind = kind;

    const GnssEpochError error =
        errors.step(kind, multipathExposure(epoch.visible_satellites, config_.satellites), refixed);
    // A clock offset between the receiver and the LiDARs: the position reported for t is where the antenna
    // was at t - time_offset_s.
    const Eigen::Vector3d timing_m =
        config_.time_offset_s == 0.0 ? Eigen::Vector3d::Zero()
                                     : Eigen::Vector3d(boat.T_map_body(t - config_.time_offset_s) * T_body_antenna.translation() -
                                                       epoch.p_map_antenna);
    epoch.error_m = error.total_m + timing_m;
    epoch.wrong_fix = error.wrong_fix;
    epoch.kind = kind;
    fixes.push_back(reportedFix(boat, epoch, error));
    truth.push_back(epoch);
  }
}

}  // namespace rivermap::sim
