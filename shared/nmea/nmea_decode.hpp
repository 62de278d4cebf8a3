#pragma once
// Field-level decoding of the sentences the log reader uses. Each decoder takes the fields after the address
// (Sentence::fields) and throws InputError "<TYPE>: field <name>: ..." for a field it cannot read. Empty
// optional fields become NaN (or -1 for counts); a position without a fix is NaN with kind kNone.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::nmea {

using Fields = std::vector<std::string_view>;

struct GgaData {
  double time_of_day_s = GnssFix::kNaN;
  double latitude_deg = GnssFix::kNaN;
  double longitude_deg = GnssFix::kNaN;
  SolutionKind kind = SolutionKind::kNone;
  int satellites_used = -1;
  double hdop = GnssFix::kNaN;
  double altitude_msl_m = GnssFix::kNaN;
  double geoid_separation_m = GnssFix::kNaN;
  double dgps_age_s = GnssFix::kNaN;
};

/// GNS carries the same solution fields as GGA (its mode letters map onto the same kinds).
using GnsData = GgaData;

struct RmcData {
  double time_of_day_s = GnssFix::kNaN;
  double latitude_deg = GnssFix::kNaN;
  double longitude_deg = GnssFix::kNaN;
  SolutionKind kind = SolutionKind::kNone;
  double speed_mps = GnssFix::kNaN;
  double course_deg = GnssFix::kNaN;
  std::optional<std::int64_t> unix_day;  ///< days since 1970-01-01 of the date field
};

struct GstData {
  double time_of_day_s = GnssFix::kNaN;
  double rms_m = GnssFix::kNaN;
  double sigma_latitude_m = GnssFix::kNaN;
  double sigma_longitude_m = GnssFix::kNaN;
  double sigma_altitude_m = GnssFix::kNaN;
};

struct HdtData {
  double heading_deg = GnssFix::kNaN;
};

struct ZdaData {
  double time_of_day_s = GnssFix::kNaN;
  std::optional<std::int64_t> unix_day;
};

GgaData decodeGga(const Fields& fields);
GnsData decodeGns(const Fields& fields);
RmcData decodeRmc(const Fields& fields);
GstData decodeGst(const Fields& fields);
HdtData decodeHdt(const Fields& fields);
ZdaData decodeZda(const Fields& fields);

/// How many fields (after the address) a whole sentence of `type` has at least: GGA 14, GNS 12, RMC 11 (NMEA 2.0;
/// later versions add the mode letter and the navigational status), GST 8, HDT 2, ZDA 6; 0 for other types.
/// A sentence without a checksum that has fewer was cut short: there is no other way to tell.
size_t wholeSentenceFieldCount(std::string_view type);

/// GGA quality 0..8; nullopt for any other value.
std::optional<SolutionKind> kindFromGgaQuality(int quality);
/// FAA mode letter of RMC/GNS (NMEA 2.3+): N A D P R F E M S; nullopt for any other letter.
std::optional<SolutionKind> kindFromModeLetter(char mode);
/// The inverse, for writers: kNone -> 'N', kSingle -> 'A', kRtkFixed -> 'R', ...
char modeLetter(SolutionKind kind);

/// Days since 1970-01-01 of a proleptic Gregorian date (valid for any year).
std::int64_t unixDay(int year, int month, int day);

}  // namespace rivermap::nmea
