#pragma once
// GNSS fixes as map-frame antenna observations with 1-sigma accuracies, and the mode they put the boat in
// (paper step 1: RTK FIX = outdoor, FLOAT or worse = indoor).
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "shared/geo/map_projection.hpp"
#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::positioning {

enum class GnssMode { kOutdoor, kIndoor };

/// Paper step 1: only an RTK fixed solution counts as outdoor.
constexpr GnssMode modeOf(nmea::SolutionKind kind) {
  return kind == nmea::SolutionKind::kRtkFixed ? GnssMode::kOutdoor : GnssMode::kIndoor;
}

struct GnssObservation {
  double stamp_s = 0.0;                                     ///< UTC s
  Eigen::Vector3d p_map_antenna = Eigen::Vector3d::Zero();  ///< antenna phase centre, map frame [m]
  double sigma_horizontal_m = 0.0;  ///< 1-sigma per horizontal axis [m]
  double sigma_vertical_m = 0.0;    ///< 1-sigma of z [m]; 1e3 when the fix carries no altitude
  nmea::SolutionKind kind = nmea::SolutionKind::kNone;
  double speed_mps = 0.0;  ///< RMC speed over ground [m/s]; NaN when the log has none
  /// RMC course over ground and HDT heading in the map frame, counter-clockwise from +x [rad]; NaN unknown.
  double course_rad = std::numeric_limits<double>::quiet_NaN();
  double heading_rad = std::numeric_limits<double>::quiet_NaN();
  bool isFix() const { return kind == nmea::SolutionKind::kRtkFixed; }
};

/// 1-sigma per solution kind when the epoch has no GST [m].
struct ObservationSettings {
  double fix_horizontal_m = 0.03, fix_vertical_m = 0.07;
  double float_horizontal_m = 0.3, float_vertical_m = 0.5;
  double dgps_horizontal_m = 0.8, dgps_vertical_m = 1.5;    ///< also PPS
  double single_horizontal_m = 2.0, single_vertical_m = 4.0;
  double min_sigma_m = 0.005;  ///< floor on GST sigmas: a receiver claiming 1 mm would dominate everything
};

/// Which solution kinds an estimator uses (FIX and FLOAT by default; DGPS also covers PPS).
struct KindSelection {
  bool use_fix = true, use_float = true, use_dgps = false, use_single = false;
  bool accepts(nmea::SolutionKind kind) const {
    switch (kind) {
      case nmea::SolutionKind::kRtkFixed: return use_fix;
      case nmea::SolutionKind::kRtkFloat: return use_float;
      case nmea::SolutionKind::kDgps:
      case nmea::SolutionKind::kPps: return use_dgps;
      case nmea::SolutionKind::kSingle: return use_single;
      default: return false;
    }
  }
};

/// One observation per fix that has a position and a stamp and is a satellite solution (single, DGPS, PPS,
/// FIX, FLOAT); dead reckoning, manual and simulated fixes are left out. z is the ellipsoidal height
/// (GGA altitude + geoid separation, or + the projection's N when the fix lacks it) minus the origin's,
/// through `projection`. GST sigmas (latitude, longitude, altitude) replace the defaults when present. RMC
/// course and HDT heading (true, clockwise from north) become map-frame angles through the grid convergence.
std::vector<GnssObservation> toObservations(const std::vector<nmea::GnssFix>& fixes,
                                            const geo::MapProjection& projection,
                                            const ObservationSettings& settings = {});

}  // namespace rivermap::positioning
