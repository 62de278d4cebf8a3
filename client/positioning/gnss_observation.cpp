#include "client/positioning/gnss_observation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace rivermap::positioning {
namespace {

using nmea::SolutionKind;

struct DefaultSigma {
  double horizontal_m, vertical_m;
};

std::optional<DefaultSigma> defaultSigma(SolutionKind kind, const ObservationSettings& s) {
  switch (kind) {
    case SolutionKind::kRtkFixed: return DefaultSigma{s.fix_horizontal_m, s.fix_vertical_m};
    case SolutionKind::kRtkFloat: return DefaultSigma{s.float_horizontal_m, s.float_vertical_m};
    case SolutionKind::kDgps:
    case SolutionKind::kPps: return DefaultSigma{s.dgps_horizontal_m, s.dgps_vertical_m};
    case SolutionKind::kSingle: return DefaultSigma{s.single_horizontal_m, s.single_vertical_m};
    default: return std::nullopt;  // no satellite solution: nothing to observe
  }
}

constexpr double kNoAltitudeSigma_m = 1e3;

GnssObservation observe(const nmea::GnssFix& fix, const DefaultSigma& sigma, const geo::MapProjection& projection,
                        const ObservationSettings& settings) {
  const double separation_m =
      std::isfinite(fix.geoid_separation_m) ? fix.geoid_separation_m : projection.spec().geoid_separation_m;
  const bool has_altitude = std::isfinite(fix.altitude_msl_m);
  geo::Geodetic g{fix.latitude_deg, fix.longitude_deg,
                  has_altitude ? fix.altitude_msl_m + separation_m : projection.spec().origin.height_ellipsoidal_m};
  GnssObservation o;
  o.stamp_s = fix.stamp_s;
  o.p_map_antenna = projection.toMap(g);
  o.kind = fix.kind;
  o.speed_mps = fix.speed_mps;
  // True azimuth (clockwise from north) -> grid azimuth -> map yaw (counter-clockwise from east).
  const double convergence_rad = projection.gridConvergence_rad(o.p_map_antenna);
  const auto mapYaw = [&](double true_deg) { return M_PI / 2.0 - (true_deg * M_PI / 180.0 - convergence_rad); };
  if (std::isfinite(fix.course_deg)) o.course_rad = std::remainder(mapYaw(fix.course_deg), 2.0 * M_PI);
  if (std::isfinite(fix.heading_deg)) o.heading_rad = std::remainder(mapYaw(fix.heading_deg), 2.0 * M_PI);
  const bool gst_h = std::isfinite(fix.sigma_latitude_m) && std::isfinite(fix.sigma_longitude_m);
  o.sigma_horizontal_m =
      gst_h ? std::sqrt(0.5 * (fix.sigma_latitude_m * fix.sigma_latitude_m + fix.sigma_longitude_m * fix.sigma_longitude_m))
            : sigma.horizontal_m;
  o.sigma_vertical_m = std::isfinite(fix.sigma_altitude_m) ? fix.sigma_altitude_m : sigma.vertical_m;
  o.sigma_horizontal_m = std::max(o.sigma_horizontal_m, settings.min_sigma_m);
  o.sigma_vertical_m = has_altitude ? std::max(o.sigma_vertical_m, settings.min_sigma_m) : kNoAltitudeSigma_m;
  if (!has_altitude) o.p_map_antenna.z() = 0.0;
  return o;
}

}  // namespace

std::vector<GnssObservation> toObservations(const std::vector<nmea::GnssFix>& fixes,
                                            const geo::MapProjection& projection,
                                            const ObservationSettings& settings) {
  std::vector<GnssObservation> out;
  out.reserve(fixes.size());
  for (const nmea::GnssFix& fix : fixes) {
    const auto sigma = defaultSigma(fix.kind, settings);
    if (!sigma || !fix.hasPosition() || !std::isfinite(fix.stamp_s)) continue;
    out.push_back(observe(fix, *sigma, projection, settings));
  }
  return out;
}

}  // namespace rivermap::positioning
