#include "shared/geo/map_projection.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "shared/core/input_error.hpp"

namespace rivermap::geo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegToRad = M_PI / 180.0;
constexpr const char* kWhat = "map projection";

// JPRCS is defined on GRS80 (JGD2011); GNSS gives WGS84. The two ellipsoids differ only in the flattening's
// 10th digit (0.1 mm in the semi-minor axis), so WGS84 and JGD2011 coordinates are taken as the same here.
constexpr double kGrs80Flattening = 1.0 / 298.257222101;
constexpr double kJprcsScale = 0.9999;
// Farther than this from the central meridian the grid's scale error exceeds 0.5 %: the zone is wrong.
constexpr double kMaxMeridianOffset_deg = 8.0;

struct ZoneOrigin {
  int latitude_deg;
  int longitude_deg;
  int longitude_min;
};

// The 19 zone origins of the Japan Plane Rectangular Coordinate System (MLIT notice No. 9 of 2002).
constexpr ZoneOrigin kJprcsOrigins[19] = {
    {33, 129, 30}, {33, 131, 0},  {36, 132, 10}, {33, 133, 30}, {36, 134, 20}, {36, 136, 0}, {36, 137, 10},
    {36, 138, 30}, {36, 139, 50}, {40, 140, 50}, {44, 140, 15}, {44, 142, 15}, {44, 144, 15}, {26, 142, 0},
    {26, 127, 30}, {26, 124, 0},  {26, 131, 0},  {20, 136, 0},  {26, 154, 0},
};

[[noreturn]] void fail(const std::string& field, const std::string& why) {
  throw InputError(std::string(kWhat) + ": field " + field + ": " + why);
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

void requireRange(double value, double low, double high, const std::string& field, const std::string& context) {
  if (!(value >= low && value <= high))
    fail(field, number(value) + " is outside [" + number(low) + ", " + number(high) + "]" + context);
}

/// Longitude difference folded into [-180, 180).
double longitudeOffset_deg(double lon_deg, double lon0_deg) {
  return std::remainder(lon_deg - lon0_deg, 360.0);
}

void validateOrigin(const Geodetic& origin, double geoid_separation_m) {
  requireRange(origin.latitude_deg, -90, 90, "origin.latitude_deg", "");
  requireRange(origin.longitude_deg, -180, 180, "origin.longitude_deg", "");
  if (!std::isfinite(origin.height_ellipsoidal_m)) fail("origin.height_ellipsoidal_m", "is not finite");
  if (!std::isfinite(geoid_separation_m)) fail("geoid_separation_m", "is not finite");
}

void requireNearMeridian(const Geodetic& origin, double central_meridian_deg, const std::string& zone_name) {
  const double offset_deg = longitudeOffset_deg(origin.longitude_deg, central_meridian_deg);
  if (std::abs(offset_deg) > kMaxMeridianOffset_deg)
    fail("origin.longitude_deg", number(origin.longitude_deg) + " is " + number(std::abs(offset_deg)) +
                                     " degrees from the central meridian of " + zone_name + " (wrong zone?)");
}

template <class Action>
auto geographicLib(Action&& action) {
  try {
    return action();
  } catch (const GeographicLib::GeographicErr& error) {
    throw InputError(std::string(kWhat) + ": " + error.what());
  }
}

bool finite(const Geodetic& g) {
  return std::isfinite(g.latitude_deg) && std::isfinite(g.longitude_deg) && std::isfinite(g.height_ellipsoidal_m);
}

}  // namespace

std::string toString(ProjectionKind kind) {
  switch (kind) {
    case ProjectionKind::kLocalEnu: return "local_enu";
    case ProjectionKind::kUtm: return "utm";
    case ProjectionKind::kJapanPlaneRectangular: return "jprcs";
  }
  return "local_enu";
}

std::optional<ProjectionKind> parseProjectionKind(std::string_view text) {
  if (text == "local_enu") return ProjectionKind::kLocalEnu;
  if (text == "utm") return ProjectionKind::kUtm;
  if (text == "jprcs") return ProjectionKind::kJapanPlaneRectangular;
  return std::nullopt;
}

Geodetic jprcsZoneOrigin(int zone) {
  if (zone < 1 || zone > 19) fail("zone", "JPRCS zone " + std::to_string(zone) + " is not in 1..19");
  const ZoneOrigin& o = kJprcsOrigins[zone - 1];
  return {static_cast<double>(o.latitude_deg), o.longitude_deg + o.longitude_min / 60.0, 0.0};
}

// ----------------------------------------------------------------------------------------------- Impl

struct MapProjection::Impl {
  ProjectionSpec spec;
  std::optional<GeographicLib::LocalCartesian> enu;    // kLocalEnu
  std::optional<GeographicLib::TransverseMercator> tm;  // kJapanPlaneRectangular
  double central_meridian_deg = 0.0;
  double zone_origin_northing_m = 0.0;  // JPRCS: TM northing of the zone origin's latitude
  bool north = true;                    // UTM hemisphere, fixed by the origin
  Eigen::Vector2d origin_grid = Eigen::Vector2d::Zero();

  explicit Impl(const ProjectionSpec& s);
  Eigen::Vector2d grid(double lat_deg, double lon_deg) const;
  /// Latitude, longitude and the convergence (degrees) at grid coordinates.
  Eigen::Vector3d fromGrid(const Eigen::Vector2d& grid_m) const;
};

MapProjection::Impl::Impl(const ProjectionSpec& s) : spec(s) {
  validateOrigin(s.origin, s.geoid_separation_m);
  const Geodetic& o = s.origin;
  switch (s.kind) {
    case ProjectionKind::kLocalEnu:
      enu.emplace(o.latitude_deg, o.longitude_deg, o.height_ellipsoidal_m);
      return;  // the origin is (0, 0, 0) by construction
    case ProjectionKind::kUtm:
      if (s.zone < 1 || s.zone > 60) fail("zone", "UTM zone " + std::to_string(s.zone) + " is not in 1..60");
      requireRange(o.latitude_deg, -80, 84, "origin.latitude_deg", " (UTM's extent; use local_enu near the poles)");
      central_meridian_deg = 6.0 * s.zone - 183.0;
      requireNearMeridian(o, central_meridian_deg, "UTM zone " + std::to_string(s.zone));
      north = o.latitude_deg >= 0;
      break;
    case ProjectionKind::kJapanPlaneRectangular: {
      const Geodetic zone_origin = jprcsZoneOrigin(s.zone);
      requireRange(o.latitude_deg, 17, 47, "origin.latitude_deg", " (JPRCS covers Japan only)");
      central_meridian_deg = zone_origin.longitude_deg;
      requireNearMeridian(o, central_meridian_deg, "JPRCS zone " + std::to_string(s.zone));
      tm.emplace(GeographicLib::Constants::GRS80_a(), kGrs80Flattening, kJprcsScale);
      double x = 0, y = 0;
      tm->Forward(central_meridian_deg, zone_origin.latitude_deg, central_meridian_deg, x, y);
      zone_origin_northing_m = y;
      break;
    }
    default:
      fail("kind", "unknown projection kind " + std::to_string(static_cast<int>(s.kind)));
  }
  origin_grid = geographicLib([&] { return grid(o.latitude_deg, o.longitude_deg); });
}

Eigen::Vector2d MapProjection::Impl::grid(double lat_deg, double lon_deg) const {
  double x = 0, y = 0, gamma = 0, k = 0;
  if (tm) {
    tm->Forward(central_meridian_deg, lat_deg, lon_deg, x, y, gamma, k);
    return {x, y - zone_origin_northing_m};
  }
  int zone = 0;
  bool point_north = true;
  GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, zone, point_north, x, y, gamma, k, spec.zone);
  // A point across the equator from the origin: express it in the origin's hemisphere (false northing).
  if (point_north != north) y += north ? -GeographicLib::UTMUPS::UTMShift() : GeographicLib::UTMUPS::UTMShift();
  return {x, y};
}

Eigen::Vector3d MapProjection::Impl::fromGrid(const Eigen::Vector2d& grid_m) const {
  double lat = 0, lon = 0, gamma = 0, k = 0;
  if (tm)
    tm->Reverse(central_meridian_deg, grid_m.x(), grid_m.y() + zone_origin_northing_m, lat, lon, gamma, k);
  else
    GeographicLib::UTMUPS::Reverse(spec.zone, north, grid_m.x(), grid_m.y(), lat, lon, gamma, k);
  return {lat, lon, gamma};
}

// ------------------------------------------------------------------------------------------ MapProjection

MapProjection::MapProjection(const ProjectionSpec& spec) : impl_(std::make_shared<const Impl>(spec)) {}

const ProjectionSpec& MapProjection::spec() const { return impl_->spec; }

Eigen::Vector2d MapProjection::toGrid(const Geodetic& g) const {
  if (!finite(g)) return {kNaN, kNaN};
  requireRange(g.latitude_deg, -90, 90, "latitude_deg", "");
  if (impl_->enu) return toMap(g).head<2>();
  return geographicLib([&] { return impl_->grid(g.latitude_deg, g.longitude_deg); });
}

Eigen::Vector3d MapProjection::toMap(const Geodetic& g) const {
  if (!finite(g)) return Eigen::Vector3d::Constant(kNaN);
  requireRange(g.latitude_deg, -90, 90, "latitude_deg", "");
  if (impl_->enu) {
    Eigen::Vector3d p;
    impl_->enu->Forward(g.latitude_deg, g.longitude_deg, g.height_ellipsoidal_m, p.x(), p.y(), p.z());
    return p;
  }
  const Eigen::Vector2d xy = toGrid(g) - impl_->origin_grid;
  return {xy.x(), xy.y(), g.height_ellipsoidal_m - impl_->spec.origin.height_ellipsoidal_m};
}

Geodetic MapProjection::toGeodetic(const Eigen::Vector3d& p_map) const {
  if (!p_map.allFinite()) return {kNaN, kNaN, kNaN};
  Geodetic g;
  if (impl_->enu) {
    impl_->enu->Reverse(p_map.x(), p_map.y(), p_map.z(), g.latitude_deg, g.longitude_deg, g.height_ellipsoidal_m);
    return g;
  }
  const Eigen::Vector3d lat_lon = geographicLib([&] { return impl_->fromGrid(p_map.head<2>() + impl_->origin_grid); });
  return {lat_lon.x(), lat_lon.y(), p_map.z() + impl_->spec.origin.height_ellipsoidal_m};
}

double MapProjection::gridConvergence_rad(const Eigen::Vector3d& p_map) const {
  if (!p_map.allFinite()) return kNaN;
  if (impl_->enu) {
    // True north at the point, in the map frame, is the second column of the local-to-map rotation.
    const Geodetic g = toGeodetic(p_map);
    std::vector<double> R(9);
    double x = 0, y = 0, z = 0;
    impl_->enu->Forward(g.latitude_deg, g.longitude_deg, g.height_ellipsoidal_m, x, y, z, R);
    return -std::atan2(R[3 * 0 + 1], R[3 * 1 + 1]);
  }
  const Eigen::Vector3d lat_lon_gamma =
      geographicLib([&] { return impl_->fromGrid(p_map.head<2>() + impl_->origin_grid); });
  return lat_lon_gamma.z() * kDegToRad;
}

}  // namespace rivermap::geo
