// Map projection: round trips in every kind, and checks against facts that do not come from our code
// (definitions of the grids, geodesic distances, the first-order meridian convergence).
#include "shared/geo/map_projection.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "shared/core/input_error.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::geo {
namespace {

using test::errorOf;

constexpr double kDeg = M_PI / 180.0;

const Geodetic kTokyo{35.6812, 139.7671, 40.0};
const Geodetic kSydney{-33.8568, 151.2153, 20.0};

ProjectionSpec spec(ProjectionKind kind, int zone, const Geodetic& origin) {
  ProjectionSpec s;
  s.kind = kind;
  s.zone = zone;
  s.origin = origin;
  s.geoid_separation_m = 36.7;
  return s;
}

std::vector<ProjectionSpec> everyKind() {
  return {spec(ProjectionKind::kLocalEnu, 0, kTokyo),
          spec(ProjectionKind::kLocalEnu, 0, kSydney),
          spec(ProjectionKind::kUtm, 54, kTokyo),
          spec(ProjectionKind::kUtm, 56, kSydney),
          spec(ProjectionKind::kUtm, 33, {0.005, 15.2, 0.0}),  // 2 km circles cross the equator
          spec(ProjectionKind::kJapanPlaneRectangular, 9, kTokyo),
          spec(ProjectionKind::kJapanPlaneRectangular, 1, {32.75, 129.87, 5.0}),
          spec(ProjectionKind::kJapanPlaneRectangular, 12, {43.06, 141.35, 20.0})};
}

/// The point `distance_m` along the geodesic from `from` at `azimuth_deg` (WGS84), at height `height_m`.
Geodetic geodesicStep(const Geodetic& from, double azimuth_deg, double distance_m, double height_m) {
  Geodetic to{0, 0, height_m};
  GeographicLib::Geodesic::WGS84().Direct(from.latitude_deg, from.longitude_deg, azimuth_deg, distance_m,
                                          to.latitude_deg, to.longitude_deg);
  return to;
}

std::string label(const ProjectionSpec& s) { return toString(s.kind) + " zone " + std::to_string(s.zone); }

TEST(MapProjection, KindNames) {
  for (auto kind : {ProjectionKind::kLocalEnu, ProjectionKind::kUtm, ProjectionKind::kJapanPlaneRectangular})
    EXPECT_EQ(parseProjectionKind(toString(kind)), kind);
  EXPECT_EQ(toString(ProjectionKind::kJapanPlaneRectangular), "jprcs");
  EXPECT_FALSE(parseProjectionKind("UTM").has_value());
}

TEST(MapProjection, OriginMapsToZeroInEveryKind) {
  for (const auto& s : everyKind()) {
    const MapProjection projection(s);
    EXPECT_LT(projection.toMap(s.origin).norm(), 1e-9) << label(s);
    EXPECT_EQ(projection.spec().zone, s.zone);
  }
}

TEST(MapProjection, RoundTripsAt2kmInEveryKind) {
  for (const auto& s : everyKind()) {
    const MapProjection projection(s);
    for (double azimuth_deg = 0; azimuth_deg < 360; azimuth_deg += 22.5) {
      for (double dh_m : {-30.0, 0.0, 250.0}) {
        const Geodetic g = geodesicStep(s.origin, azimuth_deg, 2000.0, s.origin.height_ellipsoidal_m + dh_m);
        const Eigen::Vector3d p = projection.toMap(g);
        EXPECT_NEAR(p.head<2>().norm(), 2000.0, 2.0) << label(s);  // scale within 0.1 %
        const Geodetic back = projection.toGeodetic(p);
        EXPECT_NEAR(back.latitude_deg, g.latitude_deg, 1e-9) << label(s) << " azimuth " << azimuth_deg;
        EXPECT_NEAR(back.longitude_deg, g.longitude_deg, 1e-9) << label(s) << " azimuth " << azimuth_deg;
        EXPECT_NEAR(back.height_ellipsoidal_m, g.height_ellipsoidal_m, 1e-4) << label(s);
        EXPECT_LT((projection.toMap(back) - p).norm(), 1e-4) << label(s);
      }
    }
  }
}

TEST(MapProjection, MapToGeodeticToMapAt2km) {
  for (const auto& s : everyKind()) {
    const MapProjection projection(s);
    for (double angle = 0; angle < 2 * M_PI; angle += M_PI / 5) {
      const Eigen::Vector3d p(2000 * std::cos(angle), 2000 * std::sin(angle), -12.5);
      EXPECT_LT((projection.toMap(projection.toGeodetic(p)) - p).norm(), 1e-4) << label(s);
    }
  }
}

TEST(MapProjection, CopiesShareTheProjection) {
  const MapProjection original(spec(ProjectionKind::kUtm, 54, kTokyo));
  const MapProjection copy = original;  // NOLINT(performance-unnecessary-copy-initialization)
  const Geodetic g = geodesicStep(kTokyo, 45, 1000, 10);
  EXPECT_EQ(copy.toMap(g), original.toMap(g));
}

TEST(MapProjection, JprcsZoneOriginIsGridZero) {
  // Zone IX (Tokyo) is defined at 36 N, 139 50' E; its grid coordinates there are (0, 0) by definition.
  const Geodetic ix = jprcsZoneOrigin(9);
  EXPECT_EQ(ix.latitude_deg, 36.0);
  EXPECT_DOUBLE_EQ(ix.longitude_deg, 139.0 + 50.0 / 60.0);
  EXPECT_EQ(jprcsZoneOrigin(1).longitude_deg, 129.5);
  EXPECT_EQ(jprcsZoneOrigin(19).longitude_deg, 154.0);
  for (int zone = 1; zone <= 19; ++zone) {
    const Geodetic zone_origin = jprcsZoneOrigin(zone);
    const MapProjection projection(spec(ProjectionKind::kJapanPlaneRectangular, zone, zone_origin));
    EXPECT_LT(projection.toGrid(zone_origin).norm(), 1e-6) << "zone " << zone;
  }
  // A map with its origin in Tokyo still reports the official grid coordinates of the zone origin as 0.
  const MapProjection tokyo(spec(ProjectionKind::kJapanPlaneRectangular, 9, kTokyo));
  EXPECT_LT(tokyo.toGrid(ix).norm(), 1e-6);
  EXPECT_LT((tokyo.toMap(ix).head<2>() + tokyo.toGrid(kTokyo)).norm(), 1e-6);
}

/// Meridian arc length from the equator to `latitude_deg`, from geodesics on the given ellipsoid.
double meridianArc_m(double a, double f, double latitude_deg) {
  double s12 = 0;
  GeographicLib::Geodesic(a, f).Inverse(0.0, 0.0, latitude_deg, 0.0, s12);
  return latitude_deg < 0 ? -s12 : s12;
}

TEST(MapProjection, CentralMeridianNorthingIsScaledMeridianArc) {
  using GeographicLib::Constants;
  const MapProjection utm(spec(ProjectionKind::kUtm, 54, kTokyo));  // central meridian 141 E
  EXPECT_LT((utm.toGrid({0.0, 141.0, 0}) - Eigen::Vector2d(500000, 0)).norm(), 1e-6);
  for (double lat : {10.0, 35.6812, 45.0}) {
    const Eigen::Vector2d grid = utm.toGrid({lat, 141.0, 0});
    EXPECT_NEAR(grid.x(), 500000.0, 1e-6);
    EXPECT_NEAR(grid.y(), 0.9996 * meridianArc_m(Constants::WGS84_a(), Constants::WGS84_f(), lat), 1e-4) << lat;
  }
  const double grs80_f = 1.0 / 298.257222101;
  const MapProjection jprcs(spec(ProjectionKind::kJapanPlaneRectangular, 9, kTokyo));
  const double lon0 = 139.0 + 50.0 / 60.0;
  for (double lat : {30.0, 35.6812, 40.0}) {
    const Eigen::Vector2d grid = jprcs.toGrid({lat, lon0, 0});
    const double expected_m =
        0.9999 * (meridianArc_m(Constants::GRS80_a(), grs80_f, lat) - meridianArc_m(Constants::GRS80_a(), grs80_f, 36));
    EXPECT_NEAR(grid.x(), 0.0, 1e-6);
    EXPECT_NEAR(grid.y(), expected_m, 1e-4) << lat;
  }
}

TEST(MapProjection, EastwardDistanceOnTheCentralMeridianIsScaled) {
  // On the central meridian the scale is exactly k0; 1 km away it is k0 (1 + 1.2e-8), i.e. 1e-5 m.
  // (ENU distances grow with height, by h / R: the ENU origin is on the ellipsoid here.)
  struct Case {
    ProjectionSpec spec;
    double k0;
  };
  const Case cases[] = {
      {spec(ProjectionKind::kJapanPlaneRectangular, 9, jprcsZoneOrigin(9)), 0.9999},
      {spec(ProjectionKind::kUtm, 54, {35.0, 141.0, 3.0}), 0.9996},
      {spec(ProjectionKind::kUtm, 56, {-33.0, 153.0, 3.0}), 0.9996},
      {spec(ProjectionKind::kLocalEnu, 0, {kTokyo.latitude_deg, kTokyo.longitude_deg, 0.0}), 1.0},  // on the ellipsoid
  };
  for (const auto& c : cases) {
    const MapProjection projection(c.spec);
    for (double azimuth_deg : {90.0, 270.0, 0.0}) {
      const Geodetic g = geodesicStep(c.spec.origin, azimuth_deg, 1000.0, c.spec.origin.height_ellipsoidal_m);
      const Eigen::Vector3d p = projection.toMap(g);
      EXPECT_NEAR(p.head<2>().norm(), c.k0 * 1000.0, 1e-4) << label(c.spec) << " azimuth " << azimuth_deg;
      EXPECT_EQ(azimuth_deg == 90.0, p.x() > 999.0) << label(c.spec);
    }
  }
}

TEST(MapProjection, HeightsAreRelativeToTheOrigin) {
  const MapProjection enu(spec(ProjectionKind::kLocalEnu, 0, kTokyo));
  const Eigen::Vector3d up = enu.toMap({kTokyo.latitude_deg, kTokyo.longitude_deg, kTokyo.height_ellipsoidal_m + 10});
  EXPECT_LT((up - Eigen::Vector3d(0, 0, 10)).norm(), 1e-9);
  // A tangent plane falls away from the ellipsoid by s^2 / 2N: 7.83 cm at 1 km east at 35.7 N.
  EXPECT_NEAR(enu.toMap(geodesicStep(kTokyo, 90, 1000, kTokyo.height_ellipsoidal_m)).z(), -0.0783, 0.0005);
  for (const auto& s : {spec(ProjectionKind::kUtm, 54, kTokyo), spec(ProjectionKind::kJapanPlaneRectangular, 9, kTokyo)}) {
    const MapProjection projection(s);
    EXPECT_EQ(projection.toMap(geodesicStep(kTokyo, 90, 1000, 52.5)).z(), 12.5) << label(s);
  }
}

TEST(MapProjection, GridConvergenceMatchesFirstOrderFormula) {
  // gamma = dlon sin(lat) to first order; the next term is dlon^2 cos^2(lat) / 3 relative, 7e-5 at 1 degree.
  const auto first_order = [](double lat_deg, double dlon_deg) { return dlon_deg * kDeg * std::sin(lat_deg * kDeg); };
  const MapProjection utm(spec(ProjectionKind::kUtm, 54, {36.0, 141.0, 0}));
  const MapProjection jprcs(spec(ProjectionKind::kJapanPlaneRectangular, 9, jprcsZoneOrigin(9)));
  const MapProjection sydney(spec(ProjectionKind::kUtm, 56, kSydney));  // central meridian 153 E
  const double lon9 = 139.0 + 50.0 / 60.0;
  EXPECT_NEAR(utm.gridConvergence_rad(utm.toMap({36.0, 141.0, 0})), 0.0, 1e-12);
  EXPECT_NEAR(utm.gridConvergence_rad(utm.toMap({36.0, 142.0, 0})), first_order(36, 1), 1e-3 * first_order(36, 1));
  EXPECT_NEAR(jprcs.gridConvergence_rad(jprcs.toMap({36.0, lon9 - 1, 0})), first_order(36, -1), 1e-3 * first_order(36, 1));
  const double dlon = kSydney.longitude_deg - 153.0;
  EXPECT_NEAR(sydney.gridConvergence_rad(Eigen::Vector3d::Zero()), first_order(kSydney.latitude_deg, dlon),
              1e-3 * std::abs(first_order(kSydney.latitude_deg, dlon)));
  EXPECT_GT(sydney.gridConvergence_rad(Eigen::Vector3d::Zero()), 0.0);  // west of the meridian, south

  const MapProjection enu(spec(ProjectionKind::kLocalEnu, 0, kTokyo));
  EXPECT_NEAR(enu.gridConvergence_rad(Eigen::Vector3d::Zero()), 0.0, 1e-12);
  const Geodetic east = geodesicStep(kTokyo, 90, 2000, kTokyo.height_ellipsoidal_m);
  const double expected = first_order(kTokyo.latitude_deg, east.longitude_deg - kTokyo.longitude_deg);
  EXPECT_NEAR(enu.gridConvergence_rad(enu.toMap(east)), expected, 1e-2 * expected);
}



TEST(MapProjection, BadZonesAreRefused) {
  const auto make = [](ProjectionKind kind, int zone, const Geodetic& origin) {
    return errorOf([&] { MapProjection{spec(kind, zone, origin)}; });
  };
  EXPECT_CONTAINS(make(ProjectionKind::kJapanPlaneRectangular, 0, kTokyo), "field zone: JPRCS zone 0 is not in 1..19");
  EXPECT_CONTAINS(make(ProjectionKind::kJapanPlaneRectangular, 20, kTokyo), "field zone: JPRCS zone 20");
  EXPECT_CONTAINS(make(ProjectionKind::kUtm, 0, kTokyo), "field zone: UTM zone 0 is not in 1..60");
  EXPECT_CONTAINS(make(ProjectionKind::kUtm, 61, kTokyo), "field zone: UTM zone 61");
  EXPECT_CONTAINS(make(ProjectionKind::kUtm, 50, kTokyo), "central meridian of UTM zone 50");
  EXPECT_CONTAINS(make(ProjectionKind::kJapanPlaneRectangular, 19, kTokyo), "central meridian of JPRCS zone 19");
  EXPECT_CONTAINS(errorOf([] { jprcsZoneOrigin(20); }), "zone");
}

TEST(MapProjection, BadLatitudesAreRefused) {
  const auto make = [](ProjectionKind kind, int zone, const Geodetic& origin) {
    return errorOf([&] { MapProjection{spec(kind, zone, origin)}; });
  };
  EXPECT_CONTAINS(make(ProjectionKind::kLocalEnu, 0, {91.0, 0, 0}), "field origin.latitude_deg: 91 is outside");
  EXPECT_CONTAINS(make(ProjectionKind::kLocalEnu, 0, {NAN, 0, 0}), "field origin.latitude_deg");
  EXPECT_CONTAINS(make(ProjectionKind::kLocalEnu, 0, {0, 200, 0}), "field origin.longitude_deg");
  EXPECT_CONTAINS(make(ProjectionKind::kLocalEnu, 0, {0, 0, INFINITY}), "field origin.height_ellipsoidal_m");
  EXPECT_CONTAINS(make(ProjectionKind::kUtm, 33, {85.0, 15, 0}), "field origin.latitude_deg: 85");
  EXPECT_CONTAINS(make(ProjectionKind::kJapanPlaneRectangular, 11, {60.0, 140.25, 0}), "field origin.latitude_deg: 60");
  const MapProjection utm(spec(ProjectionKind::kUtm, 54, kTokyo));
  EXPECT_CONTAINS(errorOf([&] { utm.toMap({95.0, 141.0, 0}); }), "field latitude_deg: 95");
}

TEST(MapProjection, NonFiniteInputGivesNaN) {
  for (const auto& s : everyKind()) {
    const MapProjection projection(s);
    EXPECT_TRUE(projection.toMap({NAN, 139.0, 0}).array().isNaN().all()) << label(s);
    EXPECT_TRUE(std::isnan(projection.toGeodetic(Eigen::Vector3d(0, NAN, 0)).latitude_deg)) << label(s);
    EXPECT_TRUE(std::isnan(projection.gridConvergence_rad(Eigen::Vector3d(NAN, 0, 0)))) << label(s);
  }
}

}  // namespace
}  // namespace rivermap::geo
