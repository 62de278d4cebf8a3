#include "client/replay/nmea_line_stamps.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <optional>

#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_decode.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::replay {
namespace {

constexpr double kSecondsPerDay = 86400.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct LineTime {
  double time_of_day_s = kNaN;
  std::optional<std::int64_t> unix_day;
};

LineTime decodeTime(const nmea::Sentence& s) {
  LineTime time;
  if (s.type == "GGA") time.time_of_day_s = nmea::decodeGga(s.fields).time_of_day_s;
  if (s.type == "GNS") time.time_of_day_s = nmea::decodeGns(s.fields).time_of_day_s;
  if (s.type == "GST") time.time_of_day_s = nmea::decodeGst(s.fields).time_of_day_s;
  if (s.type == "RMC") {
    const auto rmc = nmea::decodeRmc(s.fields);
    time = {rmc.time_of_day_s, rmc.unix_day};
  }
  if (s.type == "ZDA") {
    const auto zda = nmea::decodeZda(s.fields);
    time = {zda.time_of_day_s, zda.unix_day};
  }
  return time;
}

// A sentence with a bad checksum or a field we cannot read has no time we may trust.
LineTime timeOf(std::string_view line) {
  if (!nmea::hasValidChecksum(line)) return {};
  const auto sentence = nmea::splitSentence(line);
  if (!sentence) return {};
  try {
    return decodeTime(*sentence);
  } catch (const InputError&) {
    return {};
  }
}

std::vector<std::string> readLines(const std::filesystem::path& log) {
  std::ifstream in(log, std::ios::binary);
  if (!in) throw InputError(log.string() + ": cannot open the NMEA log for reading");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    const std::string_view trimmed = nmea::trimLineEnd(line);
    if (!trimmed.empty() && trimmed.front() != '#') lines.emplace_back(trimmed);
  }
  if (in.bad()) throw InputError(log.string() + ": read error");
  return lines;
}

// The day the log starts on: the first date, or the day before when the lines before it are late in a day
// that the first dated line is early in (the log began before midnight).
std::int64_t firstDay(const std::vector<LineTime>& times, const std::filesystem::path& log) {
  double first_time_s = kNaN;
  for (const auto& time : times) {
    if (std::isnan(first_time_s) && !std::isnan(time.time_of_day_s)) first_time_s = time.time_of_day_s;
    if (time.unix_day && !std::isnan(time.time_of_day_s))
      return *time.unix_day - (first_time_s > time.time_of_day_s + kSecondsPerDay / 2 ? 1 : 0);
  }
  throw InputError(log.string() + ": no RMC or ZDA sentence with a date and a time: the lines cannot be timed");
}

// Dates lines as NmeaParser dates epochs: the last date seen, one day on when the time of day jumps back 12 h.
struct DayClock {
  std::int64_t day = 0;
  double last_time_of_day_s = kNaN;

  double stamp_s(const LineTime& time) {
    if (time.unix_day)
      day = *time.unix_day;
    else if (time.time_of_day_s + kSecondsPerDay / 2 < last_time_of_day_s)
      ++day;  // past midnight
    last_time_of_day_s = time.time_of_day_s;
    return static_cast<double>(day) * kSecondsPerDay + time.time_of_day_s;
  }
};

}  // namespace

std::vector<StampedLine> readStampedNmeaLines(const std::filesystem::path& log) {
  const std::vector<std::string> lines = readLines(log);
  std::vector<LineTime> times;
  times.reserve(lines.size());
  for (const auto& line : lines) times.push_back(timeOf(line));
  DayClock clock{firstDay(times, log)};
  std::vector<StampedLine> stamped;
  stamped.reserve(lines.size());
  double stamp_s = kNaN;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!std::isnan(times[i].time_of_day_s)) stamp_s = clock.stamp_s(times[i]);
    stamped.push_back({stamp_s, lines[i]});
  }
  // Untimed lines before the first timed one (there is one: firstDay found it) go with it.
  std::size_t first_timed = 0;
  while (std::isnan(stamped[first_timed].stamp_s)) ++first_timed;
  for (std::size_t i = 0; i < first_timed; ++i) stamped[i].stamp_s = stamped[first_timed].stamp_s;
  return stamped;
}

}  // namespace rivermap::replay
