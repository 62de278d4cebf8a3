// Every gpsd regression log shipped in the real-data folder, decoded by us and compared with gpsd's own
// decoding in the .chk beside it. A .chk interleaves the log's sentences with gpsd's JSON reports; gpsd
// reports a TPV after most sentences, so one epoch has several TPVs that repeat the same values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shared/nmea/nmea_log.hpp"

namespace rivermap::nmea {
namespace {

namespace fs = std::filesystem;

constexpr double kAngleTolerance_deg = 1e-7;  // gpsd prints 9 decimals
constexpr double kAltitudeTolerance_m = 1e-3;

// "2020-03-18T13:28:19.600Z" as Unix milliseconds, with the C library as an independent reference.
std::optional<long long> isoMilliseconds(const std::string& text) {
  std::tm civil{};
  int milliseconds = 0;
  if (std::sscanf(text.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &civil.tm_year, &civil.tm_mon, &civil.tm_mday,
                  &civil.tm_hour, &civil.tm_min, &civil.tm_sec, &milliseconds) != 7)
    return std::nullopt;
  civil.tm_year -= 1900;
  civil.tm_mon -= 1;
  return static_cast<long long>(timegm(&civil)) * 1000 + milliseconds;
}

// gpsd's TPV "status": absent for a plain GPS fix, 2 DGPS, 3 RTK fixed, 4 RTK float.
std::optional<SolutionKind> kindOfGpsdStatus(const nlohmann::json& tpv) {
  if (!tpv.contains("status")) return SolutionKind::kSingle;
  switch (tpv["status"].get<int>()) {
    case 2: return SolutionKind::kDgps;
    case 3: return SolutionKind::kRtkFixed;
    case 4: return SolutionKind::kRtkFloat;
    default: return std::nullopt;
  }
}

struct LogResult {
  size_t tpvs_with_position = 0;
  size_t matched = 0;
  size_t gst_matched = 0;  ///< gpsd GST reports (accuracy) that matched
};

using FixesByTime = std::map<long long, const GnssFix*>;

// gpsd's GST report carries the GST sentence's rms and 1-sigma latitude/longitude/altitude errors.
size_t compareGst(const nlohmann::json& gst, const FixesByTime& by_time_ms, const std::string& where) {
  const auto time_ms = isoMilliseconds(gst["time"].get<std::string>());
  const auto found = time_ms ? by_time_ms.find(*time_ms) : by_time_ms.end();
  if (found == by_time_ms.end()) {
    ADD_FAILURE() << where << ": no fix for the GST at " << gst["time"];
    return 0;
  }
  const GnssFix& fix = *found->second;
  const std::pair<const char*, double> fields[] = {{"rms", fix.gst_rms_m},
                                                   {"lat", fix.sigma_latitude_m},
                                                   {"lon", fix.sigma_longitude_m},
                                                   {"alt", fix.sigma_altitude_m}};
  for (const auto& [name, ours] : fields) {
    if (gst.contains(name)) {
      EXPECT_NEAR(ours, gst[name].get<double>(), kAltitudeTolerance_m) << where << ": GST " << name;
    }
  }
  return 1;
}

LogResult compareWithGpsd(const fs::path& log, const fs::path& check) {
  NmeaStats stats;
  const std::vector<GnssFix> fixes = readNmeaLog(log, &stats);
  EXPECT_EQ(stats.bad_checksum, 0u) << log;  // gpsd's logs are clean
  FixesByTime by_time_ms;
  for (const auto& fix : fixes)
    if (std::isfinite(fix.stamp_s)) by_time_ms[std::llround(fix.stamp_s * 1000.0)] = &fix;

  LogResult result;
  std::ifstream in(check);
  std::string line;
  for (size_t line_number = 1; std::getline(in, line); ++line_number) {
    if (line.empty() || line.front() != '{') continue;
    const auto tpv = nlohmann::json::parse(line);
    if (tpv.value("class", "") == "GST" && tpv.contains("time")) {
      result.gst_matched += compareGst(tpv, by_time_ms, check.filename().string() + ":" + std::to_string(line_number));
      continue;
    }
    if (tpv.value("class", "") != "TPV" || !tpv.contains("time") || !tpv.contains("lat") || !tpv.contains("lon"))
      continue;
    ++result.tpvs_with_position;
    const std::string where = check.filename().string() + ":" + std::to_string(line_number);
    const auto time_ms = isoMilliseconds(tpv["time"].get<std::string>());
    const auto found = time_ms ? by_time_ms.find(*time_ms) : by_time_ms.end();
    if (found == by_time_ms.end() || !found->second->hasPosition()) {
      ADD_FAILURE() << where << ": no fix with a position at " << tpv["time"];
      continue;
    }
    const GnssFix& fix = *found->second;
    EXPECT_NEAR(fix.latitude_deg, tpv["lat"].get<double>(), kAngleTolerance_deg) << where;
    EXPECT_NEAR(fix.longitude_deg, tpv["lon"].get<double>(), kAngleTolerance_deg) << where;
    if (tpv.contains("altMSL")) {
      EXPECT_NEAR(fix.altitude_msl_m, tpv["altMSL"].get<double>(), kAltitudeTolerance_m) << where;
    }
    // Without a geoid separation in the log gpsd takes one from its own model; compare only the logged one.
    if (tpv.contains("altHAE") && tpv.contains("geoidSep") && std::isfinite(fix.geoid_separation_m)) {
      EXPECT_NEAR(fix.altitudeEllipsoidal_m(), tpv["altHAE"].get<double>(), kAltitudeTolerance_m) << where;
    }
    const auto kind = kindOfGpsdStatus(tpv);
    if (!kind) {
      ADD_FAILURE() << where << ": unmapped gpsd status " << tpv["status"];
      continue;
    }
    EXPECT_EQ(toString(fix.kind), toString(*kind)) << where;
    ++result.matched;
  }
  return result;
}

TEST(nmea_real_logs, EveryGpsdPositionReportMatchesOurFix) {
  const fs::path folder = fs::path(RIVERMAP_REAL_DATA_DIR) / "gnss";
  ASSERT_TRUE(fs::is_directory(folder)) << folder << " is missing (CMake cache variable RIVERMAP_REAL_DATA_DIR)";
  std::vector<fs::path> logs;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".log") logs.push_back(entry.path());
  std::sort(logs.begin(), logs.end());
  ASSERT_FALSE(logs.empty()) << "no *.log in " << folder;

  size_t total_matched = 0;
  for (const auto& log : logs) {
    SCOPED_TRACE(log.filename().string());
    const fs::path check = log.string() + ".chk";
    ASSERT_TRUE(fs::exists(check)) << check;
    const LogResult result = compareWithGpsd(log, check);
    std::cout << log.filename().string() << ": " << result.matched << " of " << result.tpvs_with_position
              << " gpsd TPVs with time and position matched, " << result.gst_matched << " GST reports\n";
    EXPECT_EQ(result.matched, result.tpvs_with_position);
    total_matched += result.matched;
  }
  EXPECT_GT(total_matched, 0u);
}

}  // namespace
}  // namespace rivermap::nmea
