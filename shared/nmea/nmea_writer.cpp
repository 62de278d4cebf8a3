#include "shared/nmea/nmea_writer.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "shared/nmea/nmea_decode.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::nmea {

namespace {

constexpr std::int64_t kMillisecondsPerDay = 86400000;
constexpr double kKnotsPerMetrePerSecond = 3600.0 / 1852.0;

struct UtcTime {
  std::int64_t millisecond_of_day = 0;
  std::optional<std::int64_t> unix_day;
};

UtcTime utcTimeOf(const GnssFix& fix) {
  UtcTime time;
  if (std::isfinite(fix.stamp_s)) {
    const auto milliseconds = static_cast<std::int64_t>(std::llround(fix.stamp_s * 1000.0));
    const std::int64_t day = milliseconds >= 0 ? milliseconds / kMillisecondsPerDay
                                               : -((-milliseconds + kMillisecondsPerDay - 1) / kMillisecondsPerDay);
    time.unix_day = day;
    time.millisecond_of_day = milliseconds - day * kMillisecondsPerDay;
  } else if (std::isfinite(fix.time_of_day_s)) {
    time.millisecond_of_day = static_cast<std::int64_t>(std::llround(fix.time_of_day_s * 1000.0)) % kMillisecondsPerDay;
  }
  return time;
}

std::string timeField(const UtcTime& time) {
  const std::int64_t ms = time.millisecond_of_day;
  char text[48];
  std::snprintf(text, sizeof(text), "%02d%02d%02d.%03d", static_cast<int>(ms / 3600000),
                static_cast<int>(ms / 60000 % 60), static_cast<int>(ms / 1000 % 60), static_cast<int>(ms % 1000));
  return text;
}

// The civil date of a day number, inverse of unixDay().
std::string dateField(const UtcTime& time) {
  if (!time.unix_day) return "";
  const std::time_t seconds = static_cast<std::time_t>(*time.unix_day * 86400);
  std::tm civil{};
  gmtime_r(&seconds, &civil);
  char text[48];
  std::snprintf(text, sizeof(text), "%02d%02d%02d", civil.tm_mday, civil.tm_mon + 1, civil.tm_year % 100);
  return text;
}

// "ddmm.mmmmmmmm,N": rounded once, in whole 1e-8 minutes, so that 59.999999999 minutes carries into the degree.
std::string angleFields(double angle_deg, int degree_digits, char positive, char negative) {
  if (!std::isfinite(angle_deg)) return ",";
  constexpr std::int64_t kUnitsPerMinute = 100000000;
  const auto units = static_cast<std::int64_t>(std::llround(std::abs(angle_deg) * 60.0 * kUnitsPerMinute));
  const std::int64_t degrees = units / (60 * kUnitsPerMinute);
  const std::int64_t minute_units = units % (60 * kUnitsPerMinute);
  char text[40];
  std::snprintf(text, sizeof(text), "%0*lld%02lld.%08lld,%c", degree_digits, static_cast<long long>(degrees),
                static_cast<long long>(minute_units / kUnitsPerMinute),
                static_cast<long long>(minute_units % kUnitsPerMinute), angle_deg < 0 ? negative : positive);
  return text;
}

std::string number(double value, int decimals) {
  if (!std::isfinite(value)) return "";
  char text[48];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string count(int value, int digits) {
  if (value < 0) return "";
  char text[16];
  std::snprintf(text, sizeof(text), "%0*d", digits, value);
  return text;
}

std::string talkerOf(const GnssFix& fix) {
  const bool valid = fix.talker.size() == 2 && std::isupper(static_cast<unsigned char>(fix.talker[0])) &&
                     std::isupper(static_cast<unsigned char>(fix.talker[1]));
  return valid ? fix.talker : "GN";
}

std::string position(const GnssFix& fix) {
  return angleFields(fix.latitude_deg, 2, 'N', 'S') + "," + angleFields(fix.longitude_deg, 3, 'E', 'W');
}

}  // namespace

std::string formatGga(const GnssFix& fix) {
  const bool has_altitude = std::isfinite(fix.altitude_msl_m);
  const bool has_separation = std::isfinite(fix.geoid_separation_m);
  return withChecksum(talkerOf(fix) + "GGA," + timeField(utcTimeOf(fix)) + "," + position(fix) + "," +
                      std::to_string(static_cast<int>(fix.kind)) + "," + count(fix.satellites_used, 2) + "," +
                      number(fix.hdop, 2) + "," + number(fix.altitude_msl_m, 4) + "," + (has_altitude ? "M" : "") +
                      "," + number(fix.geoid_separation_m, 4) + "," + (has_separation ? "M" : "") + "," +
                      number(fix.dgps_age_s, 1) + ",");
}

std::string formatRmc(const GnssFix& fix) {
  const UtcTime time = utcTimeOf(fix);
  const bool valid = fix.kind != SolutionKind::kNone;
  return withChecksum(talkerOf(fix) + "RMC," + timeField(time) + "," + (valid ? "A" : "V") + "," + position(fix) +
                      "," + number(fix.speed_mps * kKnotsPerMetrePerSecond, 4) + "," + number(fix.course_deg, 4) +
                      "," + dateField(time) + ",,," + modeLetter(fix.kind));
}

std::string formatGst(const GnssFix& fix) {
  return withChecksum(talkerOf(fix) + "GST," + timeField(utcTimeOf(fix)) + "," + number(fix.gst_rms_m, 3) +
                      ",,,," + number(fix.sigma_latitude_m, 3) + "," + number(fix.sigma_longitude_m, 3) + "," +
                      number(fix.sigma_altitude_m, 3));
}

std::string formatHdt(const GnssFix& fix) {
  return withChecksum(talkerOf(fix) + "HDT," + number(fix.heading_deg, 3) + ",T");
}

}  // namespace rivermap::nmea
