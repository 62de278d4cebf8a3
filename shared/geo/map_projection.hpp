#pragma once
// The map frame: geodetic positions (WGS84 latitude, longitude, ellipsoidal height) to metric map coordinates
// and back. Three kinds: a local tangent plane (ENU) at the origin, a UTM zone, or a zone of the Japan Plane
// Rectangular Coordinate System (JPRCS, the survey grid of Japanese river offices).
// In every kind the map frame is offset so that the origin maps to (0, 0, 0): our clouds are float32, which
// keeps only ~0.5 m of resolution at UTM northings (4e6 m) but 0.1 mm within 1 km of the origin.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace rivermap::geo {

struct Geodetic {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_ellipsoidal_m = 0.0;
};

enum class ProjectionKind { kLocalEnu, kUtm, kJapanPlaneRectangular };

std::string toString(ProjectionKind kind);  ///< "local_enu", "utm", "jprcs"
std::optional<ProjectionKind> parseProjectionKind(std::string_view text);

struct ProjectionSpec {
  ProjectionKind kind = ProjectionKind::kLocalEnu;
  int zone = 0;                   ///< UTM zone 1..60 (hemisphere from the origin's latitude) or JPRCS zone 1..19
  Geodetic origin;                ///< the map frame's origin; map = projected - projected(origin), z = h - origin h
  double geoid_separation_m = 0;  ///< N at the origin: orthometric = ellipsoidal - N (taken constant over a map)
};

/// The official origin (latitude, longitude; height 0) of JPRCS zone 1..19; throws InputError otherwise.
Geodetic jprcsZoneOrigin(int zone);

/// Immutable and cheap to copy (the GeographicLib state is shared); safe to use from several threads.
class MapProjection {
 public:
  /// Throws InputError for a bad zone, a non-finite or out-of-range origin, or an origin too far (> 8 degrees
  /// of longitude) from the zone's central meridian, where the grid's scale error grows large.
  explicit MapProjection(const ProjectionSpec& spec);

  /// x east, y north (grid north for UTM/JPRCS), z up, metres. Non-finite input gives NaN; a latitude outside
  /// [-90, 90] throws InputError.
  Eigen::Vector3d toMap(const Geodetic& g) const;
  Geodetic toGeodetic(const Eigen::Vector3d& p_map) const;

  /// The official grid coordinates (easting, northing) before the map offset: UTM with its 500 km false
  /// easting (and 10000 km false northing in the south), JPRCS from the zone origin (the survey "Y, X").
  /// For ENU it equals toMap's x, y.
  Eigen::Vector2d toGrid(const Geodetic& g) const;

  /// Meridian convergence: the bearing of grid north (the map's +y) measured clockwise from true north at
  /// p_map. grid heading = true heading - convergence. 0 at the origin of ENU and on a TM central meridian.
  double gridConvergence_rad(const Eigen::Vector3d& p_map) const;

  const ProjectionSpec& spec() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace rivermap::geo
