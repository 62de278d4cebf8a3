// The streaming reader: epoch grouping, dates, and what it skips. Input sentences carry receiver or
// independently computed checksums.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::nmea {
namespace {

constexpr double k20031123_s = 1069545600.0;  // 2003-11-23T00:00:00Z

struct Parsed {
  std::vector<GnssFix> fixes;
  NmeaStats stats;
};

Parsed parse(const std::vector<std::string>& lines) {
  NmeaParser parser;
  Parsed parsed;
  for (const auto& line : lines) parser.feed(line, parsed.fixes);
  parser.finish(parsed.fixes);
  parsed.stats = parser.stats();
  return parsed;
}

TEST(nmea_log, SentencesOfOneTimeMakeOneFixWithTheDateOfTheLaterRmc) {
  const auto parsed =
      parse({"$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,0133*6A",
             "$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,180320,11.5985,E,D*3F",
             "$GNGGA,132819.70,4134.49795443,N,09345.03431421,W,2,10,0.9,278.161,M,-31.442,M,6.6,0133*6B",
             "$GNRMC,132819.70,A,4134.49795443,N,09345.03431421,W,0.355,139.060,180320,11.5985,E,D*32"});
  ASSERT_EQ(parsed.fixes.size(), 2u);
  const GnssFix& fix = parsed.fixes[0];
  EXPECT_DOUBLE_EQ(fix.stamp_s, 1584489600.0 + 48499.6);
  EXPECT_NEAR(fix.latitude_deg, 41.574965909833333, 1e-12);
  EXPECT_DOUBLE_EQ(fix.altitude_msl_m, 278.161);
  EXPECT_DOUBLE_EQ(fix.altitudeEllipsoidal_m(), 278.161 - 31.442);
  EXPECT_EQ(fix.kind, SolutionKind::kDgps);
  EXPECT_EQ(fix.talker, "GN");
  EXPECT_DOUBLE_EQ(fix.course_deg, 124.888);
  EXPECT_DOUBLE_EQ(parsed.fixes[1].stamp_s, 1584489600.0 + 48499.7);
  EXPECT_EQ(parsed.stats.lines, 4u);
  EXPECT_EQ(parsed.stats.sentences_used, 4u);
}

TEST(nmea_log, EpochsBeforeTheFirstDateHaveNoStampLaterOnesCarryTheDate) {
  const auto parsed = parse({"$GPGST,123520.00,0.5,,,,1.2,0.8,2.5*77",
                             "$GPGGA,123520.00,4807.039,N,01131.000,E,2,08,0.9,545.5,M,46.9,M,,*60",
                             "$GPGGA,123521.00,4807.040,N,01131.000,E,2,08,0.9,545.6,M,46.9,M,,*6C",
                             "$GPRMC,123521.00,A,4807.040,N,01131.000,E,0.0,,231103,,,D*7C",
                             "$GPGGA,123522.00,4807.041,N,01131.000,E,2,08,0.9,545.7,M,46.9,M,,*6F"});
  ASSERT_EQ(parsed.fixes.size(), 3u);
  EXPECT_TRUE(std::isnan(parsed.fixes[0].stamp_s));
  EXPECT_DOUBLE_EQ(parsed.fixes[0].time_of_day_s, 45320.0);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].sigma_latitude_m, 1.2);  // the GST came before the GGA of its epoch
  EXPECT_DOUBLE_EQ(parsed.fixes[0].sigma_longitude_m, 0.8);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].sigma_altitude_m, 2.5);
  EXPECT_DOUBLE_EQ(parsed.fixes[1].stamp_s, k20031123_s + 45321.0);
  EXPECT_DOUBLE_EQ(parsed.fixes[2].stamp_s, k20031123_s + 45322.0);
}

TEST(nmea_log, CarriedDateRollsOverAtMidnight) {
  const auto parsed = parse({"$GPGGA,235959.00,4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,*60",
                             "$GPRMC,235959.00,A,4807.038,N,01131.000,E,0.0,,311299,,,R*61",
                             "$GPGGA,000000.00,4807.038,N,01131.000,E,4,08,0.9,545.4,M,46.9,M,,*61"});
  ASSERT_EQ(parsed.fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].stamp_s, 946684799.0);  // 1999-12-31T23:59:59Z
  EXPECT_DOUBLE_EQ(parsed.fixes[1].stamp_s, 946684800.0);  // 2000-01-01T00:00:00Z
  EXPECT_EQ(parsed.fixes[1].kind, SolutionKind::kRtkFixed);
}

TEST(nmea_log, ZdaGivesTheDateWhenThereIsNoRmc) {
  const auto parsed = parse({"$GPHDT,274.07,T*03",
                             "$GPGGA,194058.00,4221.8236441,N,07101.9438734,W,1,04,1.4,6.786,M,-33.057,M,,*54",
                             "$GPZDA,194058.00,07,09,2018,00,00*62"});
  ASSERT_EQ(parsed.fixes.size(), 1u);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].stamp_s, 1536278400.0 + 19 * 3600 + 40 * 60 + 58);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].heading_deg, 274.07);  // an HDT before any time joins the first epoch
}

TEST(nmea_log, HdtJoinsTheEpochInProgress) {
  const auto parsed = parse({"$GPGGA,194058.00,4221.8236441,N,07101.9438734,W,1,04,1.4,6.786,M,-33.057,M,,*54",
                             "$GPHDT,274.07,T*03",
                             "$GPGGA,194058.50,4221.8236149,N,07101.9438435,W,1,04,1.4,6.668,M,-33.057,M,,*5F"});
  ASSERT_EQ(parsed.fixes.size(), 2u);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].heading_deg, 274.07);
  EXPECT_TRUE(std::isnan(parsed.fixes[1].heading_deg));
}

TEST(nmea_log, GgaPositionAndKindWinOverAnEarlierRmcOfTheSameEpoch) {
  const auto parsed = parse({"$GLRMC,123523.00,A,4807.042,N,01131.000,E,0.0,,231103,,,F*62",
                             "$GAGGA,123523.00,4807.042,N,01131.000,E,5,08,0.9,545.8,M,46.9,M,,*74"});
  ASSERT_EQ(parsed.fixes.size(), 1u);
  EXPECT_EQ(parsed.fixes[0].talker, "GA");
  EXPECT_EQ(parsed.fixes[0].kind, SolutionKind::kRtkFloat);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].altitude_msl_m, 545.8);
  EXPECT_DOUBLE_EQ(parsed.fixes[0].stamp_s, k20031123_s + 45323.0);
}

TEST(nmea_log, RmcAloneGivesAPositionWithoutAltitude) {
  const auto parsed = parse({"$GPRMC,235959.50,A,4807.038,N,01131.000,E,022.4,084.4,311299,003.1,W*43"});
  ASSERT_EQ(parsed.fixes.size(), 1u);
  EXPECT_NEAR(parsed.fixes[0].latitude_deg, 48.1173, 1e-12);
  EXPECT_EQ(parsed.fixes[0].kind, SolutionKind::kSingle);
  EXPECT_TRUE(std::isnan(parsed.fixes[0].altitude_msl_m));
  EXPECT_DOUBLE_EQ(parsed.fixes[0].stamp_s, 946598400.0 + 86399.5);
}

TEST(nmea_log, EpochWithoutPositionSentenceGivesNoFix) {
  const auto parsed = parse({"$GPGST,123520.00,0.5,,,,1.2,0.8,2.5*77", "$GPHDT,274.07,T*03"});
  EXPECT_TRUE(parsed.fixes.empty());
  EXPECT_EQ(parsed.stats.sentences_used, 2u);
}

TEST(nmea_log, FixesComeOutWhenTheNextEpochStartsAndOnFinish) {
  NmeaParser parser;
  std::vector<GnssFix> fixes;
  parser.feed("$GPGGA,123520.00,4807.039,N,01131.000,E,2,08,0.9,545.5,M,46.9,M,,*60\r\n", fixes);
  EXPECT_TRUE(fixes.empty());
  parser.feed("$GPGGA,123521.00,4807.040,N,01131.000,E,2,08,0.9,545.6,M,46.9,M,,*6C", fixes);
  EXPECT_EQ(fixes.size(), 1u);
  parser.finish(fixes);
  EXPECT_EQ(fixes.size(), 2u);
  parser.finish(fixes);
  EXPECT_EQ(fixes.size(), 2u);
}

TEST(nmea_log, UnsupportedSentencesAreCountedAndSkipped) {
  const auto parsed = parse({"!AIVDM,1,1,,B,13aDp<PP000IwSlN?Wm@0?wN2<1T,0*29", "$PMTK001,320,2*30",
                             "$GPGSA,A,3,31,16,29,23,20,32,,,,,,,2.8,1.5,2.4*36",
                             "$GPVTG,74.45,T,89.09,M,0.00,N,0.00,K,A*29", "# a comment", ""});
  EXPECT_TRUE(parsed.fixes.empty());
  EXPECT_EQ(parsed.stats.lines, 6u);
  EXPECT_EQ(parsed.stats.unsupported, 4u);
  EXPECT_EQ(parsed.stats.sentences_used + parsed.stats.bad_checksum + parsed.stats.malformed, 0u);
}

// --- corrupt input: counted, skipped, never a crash ---

constexpr const char* kGood = "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47";

TEST(nmea_corrupt, WrongChecksumsAreRefusedMissingOnesOnlyWhenCutShort) {
  const std::string good = kGood;
  const auto parsed = parse({"$GPGGA,123519,4807.039,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",  // one digit
                             good.substr(0, good.size() - 3),  // no '*XX', but whole: used, as by gpsd
                             good.substr(0, 30),               // no checksum, 4 of 14 fields: cut short
                             good + good});                    // two whole sentences without a line end between
  ASSERT_EQ(parsed.fixes.size(), 1u);
  EXPECT_NEAR(parsed.fixes[0].latitude_deg, 48.1173, 1e-12);
  EXPECT_EQ(parsed.stats.bad_checksum, 1u);
  EXPECT_EQ(parsed.stats.cut_short, 1u);
  EXPECT_EQ(parsed.stats.sentences_used, 3u);
  EXPECT_EQ(parsed.stats.without_checksum, 1u);
}

TEST(nmea_corrupt, UnreadableFieldsAreMalformed) {
  NmeaParser parser;
  std::vector<GnssFix> fixes;
  for (const char* line : {"$GPGGA,123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,*4F",
                           "$GPGGA,123519,4861.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47",
                           "$GPGGA,256000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4B",
                           "$GPGGA,123519,4807.038,X,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*51",
                           "$GPGGA,123519*77", "$GPGGA,,,,,,0,,,,M,,M,,*66", "$GPGGAX,1*13"})
    parser.feed(line, fixes);
  parser.finish(fixes);
  EXPECT_TRUE(fixes.empty());
  EXPECT_EQ(parser.stats().malformed, 7u);
  ASSERT_EQ(parser.problems().size(), 7u);
  EXPECT_EQ(parser.problems()[0], "line 1: GGA: field quality: '9' is not 0..8");
}

TEST(nmea_corrupt, AMalformedSentenceDoesNotSplitOrSpoilAnEpoch) {
  const auto parsed = parse({kGood, "$GPGGA,256000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*4B", kGood});
  ASSERT_EQ(parsed.fixes.size(), 1u);
  EXPECT_NEAR(parsed.fixes[0].latitude_deg, 48.1173, 1e-12);
}

TEST(nmea_corrupt, GarbageBytesAndVeryLongLines) {
  std::string binary;
  for (int byte = 0; byte < 256; ++byte) binary += static_cast<char>(byte);
  const auto parsed = parse({binary, "\xff\xfe$GPGGA", std::string(100000, '$'), "$" + std::string(100000, 'A'),
                             std::string("$GPGGA,123519\0,4807.038*47", 25), "\r\n", kGood});
  ASSERT_EQ(parsed.fixes.size(), 1u);  // the good line after the junk still counts
  EXPECT_EQ(parsed.stats.lines, 7u);
  EXPECT_EQ(parsed.stats.sentences_used, 1u);
  // Bytes 0..255: 33 bytes of noise, "!\"#" cut short by the '$' after it, then a sentence with unprintable
  // bytes. \xff\xfe$GPGGA: 2 bytes of noise, then a GGA without checksum or fields (cut short).
  EXPECT_EQ(parsed.stats.malformed + parsed.stats.bad_checksum + parsed.stats.cut_short, 6u);
  EXPECT_EQ(parsed.stats.cut_short, 2u);
  EXPECT_EQ(parsed.stats.noise_bytes, 33u + 2u);
}

TEST(nmea_corrupt, RandomMutationsOfARealLogNeverThrow) {
  const std::filesystem::path log = std::filesystem::path(RIVERMAP_REAL_DATA_DIR) / "gnss" / "polarx2.log";
  std::ifstream in(log);
  ASSERT_TRUE(in) << log;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::mt19937 random(20240613);
  NmeaParser parser;
  std::vector<GnssFix> fixes;
  size_t fed = 0;
  for (int round = 0; round < 200; ++round) {
    for (std::string line : lines) {
      const int edits = static_cast<int>(random() % 4);
      for (int e = 0; e < edits && !line.empty(); ++e) {
        const size_t at = random() % line.size();
        switch (random() % 3) {
          case 0: line[at] = static_cast<char>(random() % 256); break;
          case 1: line.erase(at, random() % 8); break;
          default: line.insert(at, 1, ",*$.-9"[random() % 6]); break;
        }
      }
      ASSERT_NO_THROW(parser.feed(line, fixes));
      ++fed;
    }
  }
  parser.finish(fixes);
  const NmeaStats& stats = parser.stats();
  EXPECT_EQ(stats.lines, fed);
  EXPECT_GT(stats.bad_checksum, 0u);
  for (const auto& fix : fixes) EXPECT_FALSE(std::isnan(fix.time_of_day_s));
}

TEST(nmea_corrupt, EmptyFileGivesNothing) {
  const auto path = std::filesystem::temp_directory_path() / "rivermap_nmea_empty.nmea";
  std::ofstream(path).close();
  NmeaStats stats;
  stats.lines = 99;
  EXPECT_TRUE(readNmeaLog(path, &stats).empty());
  EXPECT_EQ(stats.lines, 0u);
  std::filesystem::remove(path);
}

TEST(nmea_corrupt, MissingFileThrowsInputErrorNamingThePath) {
  const std::string path = "/nonexistent/rivermap/missing.nmea";
  try {
    readNmeaLog(path);
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rivermap::nmea
