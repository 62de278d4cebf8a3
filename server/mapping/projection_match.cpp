#include "server/mapping/projection_match.hpp"

#include <cstdio>

namespace rivermap::mapping {

bool sameProjection(const geo::ProjectionSpec& a, const geo::ProjectionSpec& b) {
  return a.kind == b.kind && a.zone == b.zone && a.origin.latitude_deg == b.origin.latitude_deg &&
         a.origin.longitude_deg == b.origin.longitude_deg &&
         a.origin.height_ellipsoidal_m == b.origin.height_ellipsoidal_m && a.geoid_separation_m == b.geoid_separation_m;
}

std::string describeProjection(const geo::ProjectionSpec& spec) {
  char text[200];
  std::snprintf(text, sizeof text, "%s%s origin %.7f, %.7f deg, h %.3f m, N %.3f m", geo::toString(spec.kind).c_str(),
                spec.kind == geo::ProjectionKind::kLocalEnu ? "" : (" zone " + std::to_string(spec.zone)).c_str(),
                spec.origin.latitude_deg, spec.origin.longitude_deg, spec.origin.height_ellipsoidal_m,
                spec.geoid_separation_m);
  return text;
}

}  // namespace rivermap::mapping
