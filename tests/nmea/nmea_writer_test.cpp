// The writer: exact text for a hand-checked fix, and format -> parse round trips.
#include <gtest/gtest.h>

#include <vector>

#include "shared/nmea/nmea_log.hpp"
#include "shared/nmea/nmea_sentence.hpp"
#include "shared/nmea/nmea_writer.hpp"

namespace rivermap::nmea {
namespace {

GnssFix textbookFix() {
  GnssFix fix;
  fix.stamp_s = 1069545600.0 + 45319.0;  // 2003-11-23T12:35:19Z
  fix.time_of_day_s = 45319.0;
  fix.latitude_deg = 48.1173;
  fix.longitude_deg = 11.0 + 31.0 / 60.0;
  fix.altitude_msl_m = 545.4;
  fix.geoid_separation_m = 46.9;
  fix.kind = SolutionKind::kSingle;
  fix.satellites_used = 8;
  fix.hdop = 0.9;
  fix.speed_mps = 11.0 * 1852.0 / 3600.0;
  fix.course_deg = 84.4;
  fix.gst_rms_m = 0.5;
  fix.sigma_latitude_m = 1.2;
  fix.sigma_longitude_m = 0.8;
  fix.sigma_altitude_m = 2.5;
  fix.heading_deg = 274.07;
  fix.talker = "GP";
  return fix;
}

// Expected texts written by hand; checksums from an independent XOR.
TEST(nmea_writer, WritesTheExpectedSentences) {
  const GnssFix fix = textbookFix();
  EXPECT_EQ(formatGga(fix),
            "$GPGGA,123519.000,4807.03800000,N,01131.00000000,E,1,08,0.90,545.4000,M,46.9000,M,,*69");
  EXPECT_EQ(formatRmc(fix), "$GPRMC,123519.000,A,4807.03800000,N,01131.00000000,E,11.0000,84.4000,231103,,,A*6B");
  EXPECT_EQ(formatGst(fix), "$GPGST,123519.000,0.500,,,,1.200,0.800,2.500*4D");
  EXPECT_EQ(formatHdt(fix), "$GPHDT,274.070,T*33");
}

TEST(nmea_writer, AbsentValuesAreEmptyFields) {
  GnssFix fix;
  fix.time_of_day_s = 1.5;
  const std::string gga = formatGga(fix);
  EXPECT_TRUE(hasValidChecksum(gga));
  EXPECT_EQ(gga.substr(0, gga.size() - 3), "$GNGGA,000001.500,,,,,0,,,,,,,,");
  const std::string rmc = formatRmc(fix);
  EXPECT_EQ(rmc.substr(0, rmc.size() - 3), "$GNRMC,000001.500,V,,,,,,,,,,N");
}

std::vector<GnssFix> roundTrip(const std::vector<GnssFix>& fixes) {
  NmeaParser parser;
  std::vector<GnssFix> parsed;
  for (const auto& fix : fixes)
    for (const std::string& sentence : {formatGga(fix), formatRmc(fix), formatGst(fix), formatHdt(fix)}) {
      EXPECT_TRUE(hasValidChecksum(sentence)) << sentence;
      parser.feed(sentence + "\r\n", parsed);
    }
  parser.finish(parsed);
  EXPECT_EQ(parser.stats().malformed + parser.stats().bad_checksum + parser.stats().unsupported, 0u);
  return parsed;
}

TEST(nmea_writer, RoundTripKeepsValuesToTheirWrittenPrecision) {
  std::vector<GnssFix> fixes;
  const double latitudes_deg[] = {48.1173, -45.877567167, 0.000000001, -89.999999999, 41.5749659098, -0.5};
  const double longitudes_deg[] = {11.5166666667, 170.500111333, -179.999999999, 0.0, -93.7505719013, 179.9999999996};
  for (int i = 0; i < 6; ++i) {
    GnssFix fix = textbookFix();
    fix.stamp_s = 1584538099.6 + 0.1 * i;
    fix.latitude_deg = latitudes_deg[i];
    fix.longitude_deg = longitudes_deg[i];
    fix.altitude_msl_m = -12.3456 + 100.1234 * i;
    fix.geoid_separation_m = -31.442;
    fix.kind = static_cast<SolutionKind>(1 + i % 8);
    fix.talker = i % 2 ? "GN" : "GP";
    fixes.push_back(fix);
  }
  const auto parsed = roundTrip(fixes);
  ASSERT_EQ(parsed.size(), fixes.size());
  for (size_t i = 0; i < fixes.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(parsed[i].stamp_s, fixes[i].stamp_s, 1e-3);
    EXPECT_NEAR(parsed[i].latitude_deg, fixes[i].latitude_deg, 1e-9);
    EXPECT_NEAR(parsed[i].longitude_deg, fixes[i].longitude_deg, 1e-9);
    EXPECT_NEAR(parsed[i].altitude_msl_m, fixes[i].altitude_msl_m, 1e-4);
    EXPECT_NEAR(parsed[i].altitudeEllipsoidal_m(), fixes[i].altitudeEllipsoidal_m(), 1e-4);
    EXPECT_EQ(parsed[i].kind, fixes[i].kind);
    EXPECT_EQ(parsed[i].talker, fixes[i].talker);
    EXPECT_EQ(parsed[i].satellites_used, 8);
    EXPECT_NEAR(parsed[i].hdop, 0.9, 1e-9);
    EXPECT_NEAR(parsed[i].speed_mps, fixes[i].speed_mps, 1e-4);
    EXPECT_NEAR(parsed[i].course_deg, 84.4, 1e-4);
    EXPECT_NEAR(parsed[i].sigma_latitude_m, 1.2, 1e-3);
    EXPECT_NEAR(parsed[i].sigma_longitude_m, 0.8, 1e-3);
    EXPECT_NEAR(parsed[i].sigma_altitude_m, 2.5, 1e-3);
    EXPECT_NEAR(parsed[i].heading_deg, 274.07, 1e-3);
  }
}

TEST(nmea_writer, MinutesThatRoundToSixtyCarryIntoTheDegree) {
  GnssFix fix = textbookFix();
  fix.latitude_deg = 47.9999999999999;   // 47 deg 59.999999999994 min
  fix.longitude_deg = -8.99999999999999;
  const std::string gga = formatGga(fix);
  EXPECT_NE(gga.find(",4800.00000000,N,00900.00000000,W,"), std::string::npos) << gga;
  const auto parsed = roundTrip({fix});
  ASSERT_EQ(parsed.size(), 1u);
  EXPECT_NEAR(parsed[0].latitude_deg, 48.0, 1e-12);
}

TEST(nmea_writer, TimesAcrossMidnightAndDates) {
  GnssFix before = textbookFix();
  before.stamp_s = 946684799.9995;  // rounds to 2000-01-01T00:00:00.000Z
  GnssFix after = textbookFix();
  after.stamp_s = 951782400.25;  // 2000-02-29T00:00:00.250Z
  EXPECT_NE(formatRmc(before).find(",000000.000,"), std::string::npos) << formatRmc(before);
  EXPECT_NE(formatRmc(before).find(",010100,"), std::string::npos) << formatRmc(before);
  EXPECT_NE(formatRmc(after).find(",290200,"), std::string::npos) << formatRmc(after);
  const auto parsed = roundTrip({before, after});
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_DOUBLE_EQ(parsed[0].stamp_s, 946684800.0);
  EXPECT_DOUBLE_EQ(parsed[1].stamp_s, 951782400.25);
}

}  // namespace
}  // namespace rivermap::nmea
