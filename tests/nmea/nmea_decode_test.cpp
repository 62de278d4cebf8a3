// Each sentence type decoded to values worked out by hand from the sentence text (degrees = dd + mm.mmm / 60,
// 1 knot = 1852 m / 3600 s, dates from a calendar). Checksums are the receivers' or an independent XOR.
#include <gtest/gtest.h>

#include <vector>

#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_decode.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::nmea {
namespace {

Fields fieldsOf(std::string_view sentence) {
  EXPECT_TRUE(hasValidChecksum(sentence)) << sentence;
  const auto split = splitSentence(sentence);
  EXPECT_TRUE(split) << sentence;
  return split ? split->fields : Fields{};
}

TEST(nmea_decode, GgaTrimbleDgps) {
  const GgaData gga = decodeGga(fieldsOf(
      "$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,0133*6A"));
  EXPECT_DOUBLE_EQ(gga.time_of_day_s, 13 * 3600 + 28 * 60 + 19.6);
  EXPECT_NEAR(gga.latitude_deg, 41.574965909833333, 1e-12);     // 41 + 34.49795459 / 60
  EXPECT_NEAR(gga.longitude_deg, -93.750571901333333, 1e-12);   // -(93 + 45.03431408 / 60)
  EXPECT_EQ(gga.kind, SolutionKind::kDgps);
  EXPECT_EQ(gga.satellites_used, 10);
  EXPECT_DOUBLE_EQ(gga.hdop, 0.9);
  EXPECT_DOUBLE_EQ(gga.altitude_msl_m, 278.161);
  EXPECT_DOUBLE_EQ(gga.geoid_separation_m, -31.442);
  EXPECT_DOUBLE_EQ(gga.dgps_age_s, 6.6);
}

TEST(nmea_decode, GgaTextbookExampleWithoutDecimalsInTime) {
  const GgaData gga = decodeGga(fieldsOf("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"));
  EXPECT_DOUBLE_EQ(gga.time_of_day_s, 45319.0);
  EXPECT_NEAR(gga.latitude_deg, 48.1173, 1e-12);
  EXPECT_NEAR(gga.longitude_deg, 11.516666666666667, 1e-12);
  EXPECT_EQ(gga.kind, SolutionKind::kSingle);
  EXPECT_EQ(gga.satellites_used, 8);
  EXPECT_TRUE(std::isnan(gga.dgps_age_s));
}

TEST(nmea_decode, GgaRtkFloatSouthWestAndMinutesJustBelowSixty) {
  const GgaData gga = decodeGga(fieldsOf(
      "$GNGGA,000001.25,0130.00000000,S,17959.99999999,W,5,12,0.6,-1.234,M,10.0,M,1.0,0001*7D"));
  EXPECT_DOUBLE_EQ(gga.time_of_day_s, 1.25);
  EXPECT_NEAR(gga.latitude_deg, -1.5, 1e-12);
  EXPECT_NEAR(gga.longitude_deg, -179.99999999983333, 1e-12);
  EXPECT_EQ(gga.kind, SolutionKind::kRtkFloat);
  EXPECT_DOUBLE_EQ(gga.altitude_msl_m, -1.234);
}

TEST(nmea_decode, GgaWithoutFixHasNoPosition) {
  const GgaData gga = decodeGga(fieldsOf("$GPGGA,165019.000,,,,,0,00,,,M,0.0,M,,0000*5C"));
  EXPECT_DOUBLE_EQ(gga.time_of_day_s, 16 * 3600 + 50 * 60 + 19.0);
  EXPECT_TRUE(std::isnan(gga.latitude_deg));
  EXPECT_TRUE(std::isnan(gga.longitude_deg));
  EXPECT_TRUE(std::isnan(gga.altitude_msl_m));
  EXPECT_EQ(gga.kind, SolutionKind::kNone);
}

TEST(nmea_decode, GgaSatelliteFixFromZeroSatellitesIsNoFix) {
  // Hemisphere repeats its last position with quality 1 and 0 satellites while acquiring.
  const GgaData gga = decodeGga(fieldsOf(
      "$GPGGA,194055.50,4221.8236693,N,07101.9416028,W,1,00,3.3,11.111,M,-33.057,M,,*68"));
  EXPECT_EQ(gga.kind, SolutionKind::kNone);
  EXPECT_TRUE(std::isnan(gga.latitude_deg));
  EXPECT_EQ(gga.satellites_used, 0);
}

TEST(nmea_decode, GgaQualityMapsOntoKinds) {
  for (int quality = 0; quality <= 8; ++quality)
    EXPECT_EQ(kindFromGgaQuality(quality), static_cast<SolutionKind>(quality));
  EXPECT_EQ(kindFromGgaQuality(4), SolutionKind::kRtkFixed);
  EXPECT_EQ(kindFromGgaQuality(5), SolutionKind::kRtkFloat);
  EXPECT_FALSE(kindFromGgaQuality(9));
  EXPECT_FALSE(kindFromGgaQuality(-1));
}

TEST(nmea_decode, ModeLettersMapOntoKinds) {
  EXPECT_EQ(kindFromModeLetter('N'), SolutionKind::kNone);
  EXPECT_EQ(kindFromModeLetter('A'), SolutionKind::kSingle);
  EXPECT_EQ(kindFromModeLetter('D'), SolutionKind::kDgps);
  EXPECT_EQ(kindFromModeLetter('P'), SolutionKind::kPps);
  EXPECT_EQ(kindFromModeLetter('R'), SolutionKind::kRtkFixed);
  EXPECT_EQ(kindFromModeLetter('F'), SolutionKind::kRtkFloat);
  EXPECT_EQ(kindFromModeLetter('E'), SolutionKind::kDeadReckoning);
  EXPECT_EQ(kindFromModeLetter('M'), SolutionKind::kManual);
  EXPECT_EQ(kindFromModeLetter('S'), SolutionKind::kSimulated);
  EXPECT_FALSE(kindFromModeLetter('X'));
  for (int kind = 0; kind <= 8; ++kind)
    EXPECT_EQ(kindFromModeLetter(modeLetter(static_cast<SolutionKind>(kind))), static_cast<SolutionKind>(kind));
}

TEST(nmea_decode, GnsSeptentrio) {
  const GnsData gns = decodeGns(fieldsOf("$GPGNS,112257.00,3844.24011,N,00908.43828,W,AN,03,10.5,,,,*57"));
  EXPECT_DOUBLE_EQ(gns.time_of_day_s, 11 * 3600 + 22 * 60 + 57.0);
  EXPECT_NEAR(gns.latitude_deg, 38.737335166666667, 1e-12);
  EXPECT_NEAR(gns.longitude_deg, -9.140638, 1e-12);
  EXPECT_EQ(gns.kind, SolutionKind::kSingle);  // GPS autonomous, GLONASS none
  EXPECT_EQ(gns.satellites_used, 3);
  EXPECT_DOUBLE_EQ(gns.hdop, 10.5);
  EXPECT_TRUE(std::isnan(gns.altitude_msl_m));
}

TEST(nmea_decode, GnsFirstConstellationWithASolutionGivesTheKind) {
  const GnsData gns =
      decodeGns(fieldsOf("$GNGNS,101010.00,5230.1234,N,00420.5,E,NRF,14,0.8,3.5,46.1,2.0,0007,V*69"));
  EXPECT_EQ(gns.kind, SolutionKind::kRtkFixed);
  EXPECT_NEAR(gns.latitude_deg, 52.502056666666667, 1e-12);
  EXPECT_NEAR(gns.longitude_deg, 4.341666666666667, 1e-12);
  EXPECT_DOUBLE_EQ(gns.altitude_msl_m, 3.5);
  EXPECT_DOUBLE_EQ(gns.geoid_separation_m, 46.1);
  EXPECT_DOUBLE_EQ(gns.dgps_age_s, 2.0);
  EXPECT_EQ(decodeGns(fieldsOf("$GNGNS,101011.00,,,,,NN,00,,,,,*7D")).kind, SolutionKind::kNone);
}

TEST(nmea_decode, RmcTrimbleWithDateSpeedCourseAndMode) {
  const RmcData rmc = decodeRmc(fieldsOf(
      "$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,180320,11.5985,E,D*3F"));
  EXPECT_DOUBLE_EQ(rmc.time_of_day_s, 48499.6);
  EXPECT_NEAR(rmc.latitude_deg, 41.574965909833333, 1e-12);
  EXPECT_NEAR(rmc.longitude_deg, -93.750571901333333, 1e-12);
  EXPECT_NEAR(rmc.speed_mps, 0.076137777777777778, 1e-12);
  EXPECT_DOUBLE_EQ(rmc.course_deg, 124.888);
  ASSERT_TRUE(rmc.unix_day);
  EXPECT_EQ(*rmc.unix_day * 86400, 1584489600);  // 2020-03-18T00:00:00Z
  EXPECT_EQ(rmc.kind, SolutionKind::kDgps);
}

TEST(nmea_decode, RmcBeforeNmea23HasNoModeAndLastCenturyDate) {
  const RmcData rmc =
      decodeRmc(fieldsOf("$GPRMC,235959.50,A,4807.038,N,01131.000,E,022.4,084.4,311299,003.1,W*43"));
  EXPECT_EQ(rmc.kind, SolutionKind::kSingle);
  EXPECT_NEAR(rmc.speed_mps, 11.523555555555556, 1e-12);
  ASSERT_TRUE(rmc.unix_day);
  EXPECT_EQ(*rmc.unix_day * 86400, 946598400);  // 1999-12-31
}

TEST(nmea_decode, RmcVoidHasNoFix) {
  const RmcData rmc = decodeRmc(fieldsOf("$GPRMC,000000.00,V,,,,,,,010100,,,N*7D"));
  EXPECT_EQ(rmc.kind, SolutionKind::kNone);
  EXPECT_TRUE(std::isnan(rmc.latitude_deg));
  EXPECT_TRUE(std::isnan(rmc.speed_mps));
  ASSERT_TRUE(rmc.unix_day);
  EXPECT_EQ(*rmc.unix_day * 86400, 946684800);  // 2000-01-01
}

TEST(nmea_decode, GstQuectel) {
  const GstData gst = decodeGst(fieldsOf("$GPGST,150119.000,004.0,008.7,004.7,132.3,006.8,007.2,00014*71"));
  EXPECT_DOUBLE_EQ(gst.time_of_day_s, 15 * 3600 + 1 * 60 + 19.0);
  EXPECT_DOUBLE_EQ(gst.rms_m, 4.0);
  EXPECT_DOUBLE_EQ(gst.sigma_latitude_m, 6.8);
  EXPECT_DOUBLE_EQ(gst.sigma_longitude_m, 7.2);
  EXPECT_DOUBLE_EQ(gst.sigma_altitude_m, 14.0);
}

TEST(nmea_decode, GstUbloxWithoutErrorEllipse) {
  const GstData gst = decodeGst(fieldsOf("$GNGST,003956.00,235111,,,,2.3,3.5,4.0*46"));
  EXPECT_DOUBLE_EQ(gst.rms_m, 235111.0);
  EXPECT_DOUBLE_EQ(gst.sigma_latitude_m, 2.3);
  EXPECT_DOUBLE_EQ(gst.sigma_longitude_m, 3.5);
  EXPECT_DOUBLE_EQ(gst.sigma_altitude_m, 4.0);
}

TEST(nmea_decode, HdtHemisphere) {
  EXPECT_DOUBLE_EQ(decodeHdt(fieldsOf("$GPHDT,274.07,T*03")).heading_deg, 274.07);
  EXPECT_TRUE(std::isnan(decodeHdt(fieldsOf("$GPHDT,,T*1B")).heading_deg));
}

TEST(nmea_decode, ZdaHemisphere) {
  const ZdaData zda = decodeZda(fieldsOf("$GPZDA,193913.00,07,09,2018,00,00*63"));
  EXPECT_DOUBLE_EQ(zda.time_of_day_s, 19 * 3600 + 39 * 60 + 13.0);
  ASSERT_TRUE(zda.unix_day);
  EXPECT_EQ(*zda.unix_day * 86400, 1536278400);  // 2018-09-07
}

TEST(nmea_decode, UnixDayMatchesTheCalendar) {
  EXPECT_EQ(unixDay(1970, 1, 1), 0);
  EXPECT_EQ(unixDay(2000, 3, 1), 11017);   // after the leap day of a year divisible by 400
  EXPECT_EQ(unixDay(2100, 3, 1), 47541);   // 2100 has no leap day
  EXPECT_EQ(unixDay(1969, 12, 31), -1);
}

TEST(nmea_decode, UnreadableFieldsThrowNamingTypeAndField) {
  const auto message = [](std::string_view sentence) -> std::string {
    try {
      decodeGga(fieldsOf(sentence));
    } catch (const InputError& error) {
      return error.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message("$GPGGA,123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,*4F"),
            "GGA: field quality: '9' is not 0..8");
  EXPECT_EQ(message("$GPGGA,123519,4861.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47"),
            "GGA: field latitude: '4861.038' is out of range");
  EXPECT_EQ(message("$GPGGA,256000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4B"),
            "GGA: field time: '256000' is out of range");
  EXPECT_EQ(message("$GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*51"),
            "GGA: field latitude hemisphere: 'X' is not N or S");
  EXPECT_EQ(message("$GPGGA,123519,4807.0x8,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*0C"),
            "GGA: field latitude: '4807.0x8' is not [d]ddmm.mmmm");
  EXPECT_EQ(message("$GPGGA,123519*77"), "GGA: expected at least 6 fields, got 1");
}

}  // namespace
}  // namespace rivermap::nmea
