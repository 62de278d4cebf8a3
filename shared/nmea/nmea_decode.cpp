#include "shared/nmea/nmea_decode.hpp"

#include <cctype>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#include "shared/core/input_error.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::nmea {

namespace {

constexpr double kMetresPerSecondPerKnot = 1852.0 / 3600.0;

// Trailing fields a talker leaves out read as empty, like fields it leaves blank.
std::string_view fieldAt(const Fields& fields, size_t index) {
  return index < fields.size() ? fields[index] : std::string_view();
}

[[noreturn]] void fail(std::string_view type, std::string_view name, std::string_view value, std::string_view why) {
  throw InputError(std::string(type) + ": field " + std::string(name) + ": '" + std::string(value) + "' " +
                   std::string(why));
}

void requireFields(const Fields& fields, size_t minimum, std::string_view type) {
  if (fields.size() < minimum)
    throw InputError(std::string(type) + ": expected at least " + std::to_string(minimum) + " fields, got " +
                     std::to_string(fields.size()));
}

bool allDigits(std::string_view text) {
  for (const char c : text)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

double optionalNumber(std::string_view field, std::string_view type, std::string_view name) {
  if (field.empty()) return GnssFix::kNaN;
  return io::parseDouble(field, std::string(type), name);
}

int optionalCount(std::string_view field, std::string_view type, std::string_view name) {
  if (field.empty()) return -1;
  if (!allDigits(field) || field.size() > 4) fail(type, name, field, "is not a count");
  return static_cast<int>(io::parseInteger(field, std::string(type), name));
}

// "hhmmss" with optional decimals; a sentence without a time cannot be placed in an epoch, so it is required.
double timeOfDay(std::string_view field, std::string_view type) {
  if (field.empty()) fail(type, "time", field, "is empty");
  if (field.size() < 6 || !allDigits(field.substr(0, 6)) || (field.size() > 6 && field[6] != '.'))
    fail(type, "time", field, "is not hhmmss[.ss]");
  const int hours = (field[0] - '0') * 10 + (field[1] - '0');
  const int minutes = (field[2] - '0') * 10 + (field[3] - '0');
  const std::string_view second_text = field.substr(4);
  if (second_text.size() > 3 && !allDigits(second_text.substr(3))) fail(type, "time", field, "is not hhmmss[.ss]");
  const double seconds = io::parseDouble(second_text, std::string(type), "time");
  if (hours > 23 || minutes > 59 || seconds >= 61.0) fail(type, "time", field, "is out of range");
  return hours * 3600.0 + minutes * 60.0 + seconds;
}

// "dddmm.mmmm" + hemisphere letter. Degrees and minutes are split in the text, not by dividing a double by
// 100, so that the decimal minutes the talker wrote convert without an extra rounding.
double angle(std::string_view value, std::string_view hemisphere, char positive, char negative, double max_deg,
             std::string_view type, std::string_view name) {
  if (value.empty() && hemisphere.empty()) return GnssFix::kNaN;
  const size_t dot = value.find('.');
  const size_t integer_digits = dot == std::string_view::npos ? value.size() : dot;
  if (integer_digits < 2 || integer_digits > 5 || !allDigits(value.substr(0, integer_digits)) ||
      (dot != std::string_view::npos && (dot + 1 == value.size() || !allDigits(value.substr(dot + 1)))))
    fail(type, name, value, "is not [d]ddmm.mmmm");
  const std::string_view degree_text = value.substr(0, integer_digits - 2);
  const double degrees = degree_text.empty() ? 0.0 : static_cast<double>(io::parseInteger(degree_text, "", ""));
  const double minutes = io::parseDouble(value.substr(integer_digits - 2), std::string(type), name);
  const double magnitude_deg = degrees + minutes / 60.0;
  if (minutes >= 60.0 || magnitude_deg > max_deg) fail(type, name, value, "is out of range");
  if (hemisphere.size() == 1 && hemisphere[0] == positive) return magnitude_deg;
  if (hemisphere.size() == 1 && hemisphere[0] == negative) return -magnitude_deg;
  fail(type, std::string(name) + " hemisphere", hemisphere, "is not " + std::string(1, positive) + " or " +
                                                                  std::string(1, negative));
}

// A position without a fix is not a measurement, and a satellite solution from zero satellites is a stale one
// (Hemisphere receivers repeat their last position with quality 1 and 0 satellites while acquiring).
template <typename Data>
void dropPositionWithoutFix(Data& data) {
  if constexpr (!std::is_same_v<Data, RmcData>) {
    const bool satellite_solution = data.kind >= SolutionKind::kSingle && data.kind <= SolutionKind::kRtkFloat;
    if (satellite_solution && data.satellites_used == 0) data.kind = SolutionKind::kNone;
  }
  if (std::isnan(data.latitude_deg) || std::isnan(data.longitude_deg)) data.kind = SolutionKind::kNone;
  if (data.kind != SolutionKind::kNone) return;
  data.latitude_deg = GnssFix::kNaN;
  data.longitude_deg = GnssFix::kNaN;
  if constexpr (!std::is_same_v<Data, RmcData>) data.altitude_msl_m = GnssFix::kNaN;
}

// The kind of a GNS mode string (one letter per constellation): the first constellation that has a solution.
SolutionKind kindFromModeString(std::string_view modes) {
  if (modes.empty()) fail("GNS", "mode", modes, "is empty");
  SolutionKind best = SolutionKind::kNone;
  for (const char letter : modes) {
    const auto kind = kindFromModeLetter(letter);
    if (!kind) fail("GNS", "mode", modes, "has an unknown mode letter");
    if (best == SolutionKind::kNone) best = *kind;
  }
  return best;
}

std::int64_t checkedUnixDay(int year, int month, int day, std::string_view type, std::string_view text) {
  if (month < 1 || month > 12 || day < 1 || day > 31) fail(type, "date", text, "is out of range");
  return unixDay(year, month, day);
}

int digitsValue(std::string_view text) { return static_cast<int>(io::parseInteger(text, "", "")); }

}  // namespace

std::optional<SolutionKind> kindFromGgaQuality(int quality) {
  if (quality < 0 || quality > 8) return std::nullopt;
  return static_cast<SolutionKind>(quality);
}

std::optional<SolutionKind> kindFromModeLetter(char mode) {
  switch (mode) {
    case 'N': return SolutionKind::kNone;
    case 'A': return SolutionKind::kSingle;
    case 'D': return SolutionKind::kDgps;
    case 'P': return SolutionKind::kPps;
    case 'R': return SolutionKind::kRtkFixed;
    case 'F': return SolutionKind::kRtkFloat;
    case 'E': return SolutionKind::kDeadReckoning;
    case 'M': return SolutionKind::kManual;
    case 'S': return SolutionKind::kSimulated;
    default: return std::nullopt;
  }
}

char modeLetter(SolutionKind kind) {
  static constexpr char kLetters[] = {'N', 'A', 'D', 'P', 'R', 'F', 'E', 'M', 'S'};
  return kLetters[static_cast<int>(kind)];
}

std::int64_t unixDay(int year, int month, int day) {
  // Count years from March so that the leap day is the last day of a year, in 400-year eras of 146097 days.
  const std::int64_t y = static_cast<std::int64_t>(year) - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t year_of_era = y - era * 400;
  const std::int64_t day_of_year = (153 * ((month + 9) % 12) + 2) / 5 + day - 1;
  const std::int64_t day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;  // 719468: days from 0000-03-01 to 1970-01-01
}

size_t wholeSentenceFieldCount(std::string_view type) {
  static constexpr std::pair<std::string_view, size_t> kFieldCounts[] = {
      {"GGA", 14}, {"GNS", 12}, {"RMC", 11}, {"GST", 8}, {"HDT", 2}, {"ZDA", 6}};
  for (const auto& [known_type, count] : kFieldCounts)
    if (type == known_type) return count;
  return 0;
}

GgaData decodeGga(const Fields& f) {
  requireFields(f, 6, "GGA");
  GgaData data;
  data.time_of_day_s = timeOfDay(f[0], "GGA");
  data.latitude_deg = angle(f[1], f[2], 'N', 'S', 90.0, "GGA", "latitude");
  data.longitude_deg = angle(f[3], f[4], 'E', 'W', 180.0, "GGA", "longitude");
  const int quality = f[5].size() == 1 ? optionalCount(f[5], "GGA", "quality") : -1;
  const auto kind = kindFromGgaQuality(quality);
  if (!kind) fail("GGA", "quality", f[5], "is not 0..8");
  data.kind = *kind;
  data.satellites_used = optionalCount(fieldAt(f, 6), "GGA", "satellites");
  data.hdop = optionalNumber(fieldAt(f, 7), "GGA", "hdop");
  data.altitude_msl_m = optionalNumber(fieldAt(f, 8), "GGA", "altitude");
  data.geoid_separation_m = optionalNumber(fieldAt(f, 10), "GGA", "geoid separation");
  data.dgps_age_s = optionalNumber(fieldAt(f, 12), "GGA", "dgps age");
  dropPositionWithoutFix(data);
  return data;
}

GnsData decodeGns(const Fields& f) {
  requireFields(f, 6, "GNS");
  GnsData data;
  data.time_of_day_s = timeOfDay(f[0], "GNS");
  data.latitude_deg = angle(f[1], f[2], 'N', 'S', 90.0, "GNS", "latitude");
  data.longitude_deg = angle(f[3], f[4], 'E', 'W', 180.0, "GNS", "longitude");
  data.kind = kindFromModeString(f[5]);
  data.satellites_used = optionalCount(fieldAt(f, 6), "GNS", "satellites");
  data.hdop = optionalNumber(fieldAt(f, 7), "GNS", "hdop");
  data.altitude_msl_m = optionalNumber(fieldAt(f, 8), "GNS", "altitude");
  data.geoid_separation_m = optionalNumber(fieldAt(f, 9), "GNS", "geoid separation");
  data.dgps_age_s = optionalNumber(fieldAt(f, 10), "GNS", "dgps age");
  dropPositionWithoutFix(data);
  return data;
}

RmcData decodeRmc(const Fields& f) {
  requireFields(f, 9, "RMC");
  RmcData data;
  data.time_of_day_s = timeOfDay(f[0], "RMC");
  if (f[1] != "A" && f[1] != "V") fail("RMC", "status", f[1], "is not A or V");
  data.latitude_deg = angle(f[2], f[3], 'N', 'S', 90.0, "RMC", "latitude");
  data.longitude_deg = angle(f[4], f[5], 'E', 'W', 180.0, "RMC", "longitude");
  const double speed_kn = optionalNumber(f[6], "RMC", "speed");
  data.speed_mps = speed_kn * kMetresPerSecondPerKnot;
  data.course_deg = optionalNumber(f[7], "RMC", "course");
  if (!f[8].empty()) {
    if (f[8].size() != 6 || !allDigits(f[8])) fail("RMC", "date", f[8], "is not ddmmyy");
    const int yy = digitsValue(f[8].substr(4, 2));
    data.unix_day = checkedUnixDay(yy < 80 ? 2000 + yy : 1900 + yy, digitsValue(f[8].substr(2, 2)),
                                   digitsValue(f[8].substr(0, 2)), "RMC", f[8]);
  }
  // Before NMEA 2.3 there is no mode letter and status A alone means an autonomous fix.
  const std::string_view mode = fieldAt(f, 11);
  data.kind = SolutionKind::kSingle;
  if (!mode.empty()) {
    const auto kind = mode.size() == 1 ? kindFromModeLetter(mode[0]) : std::nullopt;
    if (!kind) fail("RMC", "mode", mode, "is not a mode letter");
    data.kind = *kind;
  }
  if (f[1] == "V") data.kind = SolutionKind::kNone;
  dropPositionWithoutFix(data);
  return data;
}

GstData decodeGst(const Fields& f) {
  requireFields(f, 8, "GST");
  GstData data;
  data.time_of_day_s = timeOfDay(f[0], "GST");
  data.rms_m = optionalNumber(f[1], "GST", "rms");
  data.sigma_latitude_m = optionalNumber(f[5], "GST", "latitude sigma");
  data.sigma_longitude_m = optionalNumber(f[6], "GST", "longitude sigma");
  data.sigma_altitude_m = optionalNumber(f[7], "GST", "altitude sigma");
  return data;
}

HdtData decodeHdt(const Fields& f) {
  requireFields(f, 1, "HDT");
  const std::string_view reference = fieldAt(f, 1);
  if (!reference.empty() && reference != "T") fail("HDT", "reference", reference, "is not T");
  HdtData data;
  data.heading_deg = optionalNumber(f[0], "HDT", "heading");
  if (data.heading_deg < 0.0 || data.heading_deg > 360.0) fail("HDT", "heading", f[0], "is out of range");
  return data;
}

ZdaData decodeZda(const Fields& f) {
  requireFields(f, 4, "ZDA");
  ZdaData data;
  data.time_of_day_s = timeOfDay(f[0], "ZDA");
  if (f[1].empty() && f[2].empty() && f[3].empty()) return data;
  const std::string text = std::string(f[1]) + "," + std::string(f[2]) + "," + std::string(f[3]);
  if (f[1].size() != 2 || f[2].size() != 2 || f[3].size() != 4 || !allDigits(f[1]) || !allDigits(f[2]) ||
      !allDigits(f[3]))
    fail("ZDA", "date", text, "is not dd,mm,yyyy");
  data.unix_day = checkedUnixDay(digitsValue(f[3]), digitsValue(f[2]), digitsValue(f[1]), "ZDA", text);
  return data;
}

}  // namespace rivermap::nmea
