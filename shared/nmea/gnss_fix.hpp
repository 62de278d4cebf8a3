#pragma once
// One GNSS epoch as NMEA 0183 describes it: GGA/GNS (position, solution kind), RMC (date, speed, course),
// GST (accuracy), HDT (heading). Fields a log does not carry are NaN (or -1 for counts).
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace rivermap::nmea {

/// GGA quality indicator (NMEA 0183 v4.1). GNS mode letters map onto the same kinds.
enum class SolutionKind : int {
  kNone = 0,
  kSingle = 1,
  kDgps = 2,
  kPps = 3,
  kRtkFixed = 4,
  kRtkFloat = 5,
  kDeadReckoning = 6,
  kManual = 7,
  kSimulated = 8,
};

std::string_view toString(SolutionKind kind);  ///< "none", "single", "dgps", "pps", "rtk_fixed", ...

struct GnssFix {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  double stamp_s = kNaN;        ///< UTC seconds since the Unix epoch; NaN until a date (RMC) is known
  double time_of_day_s = kNaN;  ///< UTC seconds since midnight, from the sentence's time field
  double latitude_deg = kNaN;   ///< WGS84, north positive
  double longitude_deg = kNaN;  ///< WGS84, east positive
  double altitude_msl_m = kNaN;     ///< orthometric height (GGA altitude)
  double geoid_separation_m = kNaN; ///< ellipsoid minus geoid (GGA field 11)
  SolutionKind kind = SolutionKind::kNone;  ///< kNone = no fix; the reader then leaves the position NaN
  int satellites_used = -1;
  double hdop = kNaN;
  double dgps_age_s = kNaN;
  double gst_rms_m = kNaN;         ///< GST: RMS of the pseudorange residuals
  double sigma_latitude_m = kNaN;  ///< GST: 1-sigma error of latitude
  double sigma_longitude_m = kNaN; ///< GST: 1-sigma error of longitude
  double sigma_altitude_m = kNaN;  ///< GST: 1-sigma error of altitude
  double speed_mps = kNaN;         ///< RMC speed over ground
  double course_deg = kNaN;        ///< RMC course over ground, true
  double heading_deg = kNaN;       ///< HDT true heading
  std::string talker;              ///< "GP", "GN", ... of the position sentence

  double altitudeEllipsoidal_m() const { return altitude_msl_m + geoid_separation_m; }
  bool hasPosition() const { return std::isfinite(latitude_deg) && std::isfinite(longitude_deg); }
};

}  // namespace rivermap::nmea
