#include "client/replay/nmea_time_shift.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <optional>
#include <vector>

#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::replay {
namespace {

constexpr double kDay_s = 86400.0;

struct TimeField {
  double seconds_of_day = 0.0;
  int decimals = 0;
};

std::optional<TimeField> parseTime(std::string_view field) {
  if (field.size() < 6) return std::nullopt;
  const std::string text(field);
  int hh = 0, mm = 0;
  double ss = 0.0;
  if (std::sscanf(text.c_str(), "%2d%2d%lf", &hh, &mm, &ss) != 3) return std::nullopt;
  const auto dot = field.find('.');
  return TimeField{hh * 3600.0 + mm * 60.0 + ss, dot == std::string_view::npos ? 0 : static_cast<int>(field.size() - dot - 1)};
}

std::string formatTime(double seconds_of_day, int decimals) {
  decimals = std::clamp(decimals, 0, 6);
  const double scale = std::pow(10.0, decimals);
  auto ticks = static_cast<long long>(std::llround(seconds_of_day * scale));
  const auto day_ticks = static_cast<long long>(std::llround(kDay_s * scale));
  ticks = ((ticks % day_ticks) + day_ticks) % day_ticks;
  const long long whole = ticks / static_cast<long long>(scale), fraction = ticks % static_cast<long long>(scale);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%02lld%02lld%02lld", whole / 3600, whole / 60 % 60, whole % 60);
  std::string out(buffer);
  if (decimals > 0) {
    std::snprintf(buffer, sizeof buffer, ".%0*lld", decimals, fraction);
    out += buffer;
  }
  return out;
}

/// Days since 1970-01-01 of a civil date, and back (proleptic Gregorian, UTC).
long long daysOf(int year, int month, int day) {
  std::tm tm{};
  tm.tm_year = year - 1900, tm.tm_mon = month - 1, tm.tm_mday = day;
  return static_cast<long long>(timegm(&tm) / 86400);
}
std::tm dateOf(long long days) {
  const std::time_t t = static_cast<std::time_t>(days * 86400);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return tm;
}

bool allDigits(const std::string& text) {
  if (text.empty()) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace

std::string shiftNmeaTime(std::string_view sentence, double shift_s) {
  const std::string_view body_line = nmea::trimLineEnd(sentence);
  const std::string_view ending = sentence.substr(body_line.size());
  if (!nmea::hasValidChecksum(body_line)) return std::string(sentence);
  const auto split = nmea::splitSentence(body_line);
  if (!split || split->proprietary || split->encapsulated) return std::string(sentence);
  const std::string_view type = split->type;
  std::vector<std::string> fields(split->fields.begin(), split->fields.end());
  const int time_index = type == "GLL" ? 4 : (type == "GGA" || type == "RMC" || type == "GST" || type == "GNS" || type == "ZDA") ? 0 : -1;
  if (time_index < 0 || static_cast<int>(fields.size()) <= time_index) return std::string(sentence);
  const auto time = parseTime(fields[time_index]);
  if (!time) return std::string(sentence);
  const double shifted_s = time->seconds_of_day + shift_s;
  const auto day_shift = static_cast<long long>(std::floor(shifted_s / kDay_s));
  fields[time_index] = formatTime(shifted_s, time->decimals);
  if (type == "RMC" && fields.size() > 8 && fields[8].size() == 6 && allDigits(fields[8])) {  // ddmmyy
    const int dd = std::stoi(fields[8].substr(0, 2)), mo = std::stoi(fields[8].substr(2, 2)), yy = std::stoi(fields[8].substr(4, 2));
    const std::tm d = dateOf(daysOf(yy < 80 ? 2000 + yy : 1900 + yy, mo, dd) + day_shift);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%02d%02d%02d", d.tm_mday, d.tm_mon + 1, d.tm_year % 100);
    fields[8] = buffer;
  } else if (type == "ZDA" && fields.size() > 3 && allDigits(fields[1]) && allDigits(fields[2]) && allDigits(fields[3])) {
    const std::tm d = dateOf(daysOf(std::stoi(fields[3]), std::stoi(fields[2]), std::stoi(fields[1])) + day_shift);
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%02d", d.tm_mday), fields[1] = buffer;
    std::snprintf(buffer, sizeof buffer, "%02d", d.tm_mon + 1), fields[2] = buffer;
    fields[3] = std::to_string(d.tm_year + 1900);
  }
  std::string body(split->address);
  for (const auto& field : fields) body += "," + field;
  return nmea::withChecksum(body) + std::string(ending);
}

}  // namespace rivermap::replay
