#include "client/onboard/event_log.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "shared/core/input_error.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::onboard {

namespace {

constexpr std::size_t kFields = 20;

/// "nan" (a field the receiver did not give) or a finite number.
double parseOrNan(std::string_view field, const std::string& where, std::string_view name) {
  if (field == "nan" || field == "-nan") return nmea::GnssFix::kNaN;
  return io::parseDouble(field, where, name);
}

void append(std::string& line, double value) {
  char number[32];
  std::snprintf(number, sizeof(number), ",%.17g", value);  // 17 digits: reads back as the same double
  line += number;
}

}  // namespace

const char* eventLogHeader() {
  return "host_s,event,lidar,stamp_s,kind,latitude_deg,longitude_deg,altitude_msl_m,geoid_separation_m,satellites_used,"
         "hdop,dgps_age_s,gst_rms_m,sigma_latitude_m,sigma_longitude_m,sigma_altitude_m,speed_mps,course_deg,heading_deg,"
         "talker\n";
}

void formatEventRow(double host_s, const std::string* lidar, double sweep_stamp_s, const nmea::GnssFix* fix, std::string& line) {
  char head[128];
  std::snprintf(head, sizeof(head), "%.6f,%s,", host_s, fix ? "gnss" : "sweep");
  line = head;
  if (!fix) {
    line += *lidar;
    append(line, sweep_stamp_s);
    line += ",,,,,,,,,,,,,,,,\n";
    return;
  }
  append(line, fix->stamp_s);
  line += "," + std::to_string(static_cast<int>(fix->kind));
  for (double v : {fix->latitude_deg, fix->longitude_deg, fix->altitude_msl_m, fix->geoid_separation_m}) append(line, v);
  line += "," + std::to_string(fix->satellites_used);
  for (double v : {fix->hdop, fix->dgps_age_s, fix->gst_rms_m, fix->sigma_latitude_m, fix->sigma_longitude_m,
                   fix->sigma_altitude_m, fix->speed_mps, fix->course_deg, fix->heading_deg})
    append(line, v);
  line += "," + fix->talker + "\n";
}

std::vector<LoggedEvent> readEventLog(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read the event log");
  std::string line;
  if (!std::getline(in, line) || line + "\n" != eventLogHeader())
    throw InputError(path.string() + ": line 1: not an event log header (" + eventLogHeader() + ")");
  std::vector<LoggedEvent> events;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = path.string() + ": line " + std::to_string(number);
    const auto f = io::splitFields(line, ',');
    if (f.size() != kFields) throw InputError(where + ": expected " + std::to_string(kFields) + " fields, found " + std::to_string(f.size()));
    LoggedEvent e;
    e.host_s = io::parseDouble(f[0], where, "host_s");
    e.stamp_s = io::parseDouble(f[3], where, "stamp_s");
    if (f[1] == "sweep") {
      e.sweep = true;
      e.lidar = std::string(f[2]);
      if (e.lidar.empty()) throw InputError(where + ": field lidar: empty for a sweep");
    } else if (f[1] == "gnss") {
      nmea::GnssFix& fix = e.fix;
      fix.stamp_s = e.stamp_s;
      fix.time_of_day_s = std::fmod(e.stamp_s, 86400.0);
      const long long kind = io::parseInteger(f[4], where, "kind");
      if (kind < 0 || kind > static_cast<long long>(nmea::SolutionKind::kSimulated))
        throw InputError(where + ": field kind: " + std::to_string(kind) + " is not a GGA quality (0-8)");
      fix.kind = static_cast<nmea::SolutionKind>(kind);
      fix.latitude_deg = parseOrNan(f[5], where, "latitude_deg");
      fix.longitude_deg = parseOrNan(f[6], where, "longitude_deg");
      fix.altitude_msl_m = parseOrNan(f[7], where, "altitude_msl_m");
      fix.geoid_separation_m = parseOrNan(f[8], where, "geoid_separation_m");
      fix.satellites_used = static_cast<int>(io::parseInteger(f[9], where, "satellites_used"));
      double* rest[] = {&fix.hdop, &fix.dgps_age_s, &fix.gst_rms_m, &fix.sigma_latitude_m, &fix.sigma_longitude_m,
                        &fix.sigma_altitude_m, &fix.speed_mps, &fix.course_deg, &fix.heading_deg};
      const char* names[] = {"hdop", "dgps_age_s", "gst_rms_m", "sigma_latitude_m", "sigma_longitude_m",
                             "sigma_altitude_m", "speed_mps", "course_deg", "heading_deg"};
      for (std::size_t i = 0; i < 9; ++i) *rest[i] = parseOrNan(f[10 + i], where, names[i]);
      fix.talker = std::string(f[19]);
    } else {
      throw InputError(where + ": field event: \"" + std::string(f[1]) + "\" is neither sweep nor gnss");
    }
    events.push_back(std::move(e));
  }
  return events;
}

}  // namespace rivermap::onboard
