// NMEA as real receivers write it: doubled '$', no checksums, UBX and RTCM 3 frames between the sentences,
// proprietary sentences, sentences cut short. Each log is generated here from known fixes, with checksums,
// UBX checksums and RTCM 3 CRCs computed by this test (and anchored to published check values), read back from
// a file by readNmeaLog() and compared with the known fixes and with the clean log's.
//
// gpsd 3.22 (gpsfake -1 -p) gives the same positions on these logs; to look again, set RIVERMAP_NMEA_TEST_LOGS
// to a folder: the logs are then kept there (else they go to the temp folder and are removed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "shared/nmea/nmea_log.hpp"

namespace rivermap::nmea {
namespace {

namespace fs = std::filesystem;

// --- independent framing ---

std::string hexChecksum(const std::string& body) {
  unsigned sum = 0;
  for (const char c : body) sum ^= static_cast<unsigned char>(c);
  char text[3];
  std::snprintf(text, sizeof(text), "%02X", sum);
  return text;
}

struct Style {
  std::string start = "$";
  bool checksum = true;
};

std::string sentence(const std::string& body, const Style& style = {}) {
  return style.start + body + (style.checksum ? "*" + hexChecksum(body) : "") + "\r\n";
}

std::string ubxFrame(unsigned char message_class, unsigned char id, const std::string& payload) {
  std::string frame = "\xB5\x62";
  frame += static_cast<char>(message_class);
  frame += static_cast<char>(id);
  frame += static_cast<char>(payload.size() & 0xFF);
  frame += static_cast<char>(payload.size() >> 8);
  frame += payload;
  unsigned char a = 0, b = 0;
  for (size_t i = 2; i < frame.size(); ++i) {
    a = static_cast<unsigned char>(a + static_cast<unsigned char>(frame[i]));
    b = static_cast<unsigned char>(b + a);
  }
  return frame + static_cast<char>(a) + static_cast<char>(b);
}

// CRC-24Q by table (the library computes it bit by bit).
std::uint32_t crc24q(const std::string& bytes) {
  static const std::vector<std::uint32_t> table = [] {
    std::vector<std::uint32_t> entries(256);
    for (std::uint32_t byte = 0; byte < 256; ++byte) {
      std::uint32_t crc = byte << 16;
      for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x800000) ? (crc << 1) ^ 0x864CFB : crc << 1;
      entries[byte] = crc & 0xFFFFFF;
    }
    return entries;
  }();
  std::uint32_t crc = 0;
  for (const char c : bytes)
    crc = ((crc << 8) ^ table[((crc >> 16) ^ static_cast<unsigned char>(c)) & 0xFF]) & 0xFFFFFF;
  return crc;
}

std::string rtcm3Frame(const std::string& payload) {
  std::string frame = "\xD3";
  frame += static_cast<char>(payload.size() >> 8);
  frame += static_cast<char>(payload.size() & 0xFF);
  frame += payload;
  const std::uint32_t crc = crc24q(frame);
  return frame + static_cast<char>(crc >> 16) + static_cast<char>((crc >> 8) & 0xFF) + static_cast<char>(crc & 0xFF);
}

TEST(nmea_quirks_framing, MatchesPublishedCheckValues) {
  EXPECT_EQ(crc24q("123456789"), 0xCDE703u);  // CRC-24Q's check value (as CRC-24/LTE-A)
  EXPECT_EQ(ubxFrame(0x06, 0x00, ""), std::string("\xB5\x62\x06\x00\x00\x00\x06\x18", 8));  // u-blox: poll CFG-PRT
  EXPECT_EQ(hexChecksum("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"), "47");
}

// --- known fixes ---

constexpr double kApril2nd2024_s = 1712016000.0;  // 2024-04-02T00:00:00Z

struct KnownFix {
  int hhmmss;
  int latitude_deg;
  double latitude_min;
  int longitude_deg;
  double longitude_min;
  double altitude_msl_m;
  int gga_quality;
  char rmc_mode;
  SolutionKind kind;
};

const std::vector<KnownFix> kKnown = {
    {92750, 51, 20.1234, 6, 45.6789, 21.5, 1, 'A', SolutionKind::kSingle},
    {92751, 51, 20.1245, 6, 45.6801, 21.6, 2, 'D', SolutionKind::kDgps},
    {92752, 51, 20.1256, 6, 45.6813, 21.7, 4, 'R', SolutionKind::kRtkFixed},
    {92753, 51, 20.1267, 6, 45.6825, 21.8, 5, 'F', SolutionKind::kRtkFloat},
    {92754, 51, 20.1278, 6, 45.6837, 21.9, 2, 'D', SolutionKind::kDgps},
};

std::string position(const KnownFix& fix) {
  char text[64];
  std::snprintf(text, sizeof(text), "%02d%07.4f,N,%03d%07.4f,E", fix.latitude_deg, fix.latitude_min,
                fix.longitude_deg, fix.longitude_min);
  return text;
}

std::string ggaBody(const KnownFix& fix) {
  char text[160];
  std::snprintf(text, sizeof(text), "GPGGA,%06d.00,%s,%d,09,0.8,%.1f,M,47.0,M,,", fix.hhmmss, position(fix).c_str(),
                fix.gga_quality, fix.altitude_msl_m);
  return text;
}

std::string rmcBody(const KnownFix& fix) {
  char text[160];
  std::snprintf(text, sizeof(text), "GPRMC,%06d.00,A,%s,1.5,87.0,020424,,,%c", fix.hhmmss, position(fix).c_str(),
                fix.rmc_mode);
  return text;
}

double timeOfDay_s(int hhmmss) { return hhmmss / 10000 * 3600.0 + hhmmss / 100 % 100 * 60.0 + hhmmss % 100; }

/// The clean log: GGA then RMC per epoch; `between` goes after every sentence.
std::string receiverLog(const Style& style = {}, const std::string& between = "") {
  std::string text;
  for (const auto& fix : kKnown)
    text += sentence(ggaBody(fix), style) + between + sentence(rmcBody(fix), style) + between;
  return text;
}

void expectKnownFixes(const std::vector<GnssFix>& fixes) {
  ASSERT_EQ(fixes.size(), kKnown.size());
  for (size_t i = 0; i < fixes.size(); ++i) {
    SCOPED_TRACE("fix " + std::to_string(i));
    const KnownFix& known = kKnown[i];
    EXPECT_DOUBLE_EQ(fixes[i].stamp_s, kApril2nd2024_s + timeOfDay_s(known.hhmmss));
    EXPECT_NEAR(fixes[i].latitude_deg, known.latitude_deg + known.latitude_min / 60.0, 1e-12);
    EXPECT_NEAR(fixes[i].longitude_deg, known.longitude_deg + known.longitude_min / 60.0, 1e-12);
    EXPECT_DOUBLE_EQ(fixes[i].altitude_msl_m, known.altitude_msl_m);
    EXPECT_EQ(toString(fixes[i].kind), toString(known.kind));
    EXPECT_NEAR(fixes[i].speed_mps, 1.5 * 1852.0 / 3600.0, 1e-12);
  }
}

// --- files ---

fs::path logFolder() {
  if (const char* kept = std::getenv("RIVERMAP_NMEA_TEST_LOGS")) return kept;
  return fs::temp_directory_path();
}

class nmea_quirks_files : public ::testing::Test {
 protected:
  std::vector<GnssFix> readLog(const std::string& name, const std::string& bytes, NmeaStats& stats) {
    const fs::path path = logFolder() / ("rivermap_nmea_quirks_" + name + ".nmea");
    std::ofstream(path, std::ios::binary) << bytes;
    written_.push_back(path);
    return readNmeaLog(path, &stats);
  }
  void TearDown() override {
    if (!std::getenv("RIVERMAP_NMEA_TEST_LOGS"))
      for (const auto& path : written_) fs::remove(path);
  }
  std::vector<fs::path> written_;
};

TEST_F(nmea_quirks_files, DoubledDollarGivesTheSameFixesAsTheSingleOne) {
  NmeaStats single_stats, doubled_stats;
  const auto single = readLog("single_dollar", receiverLog(), single_stats);
  const auto doubled = readLog("doubled_dollar", receiverLog({"$$", true}), doubled_stats);
  expectKnownFixes(single);
  expectKnownFixes(doubled);
  EXPECT_EQ(doubled_stats.sentences_used, 10u);
  EXPECT_EQ(doubled_stats.sentences_used, single_stats.sentences_used);
  EXPECT_EQ(doubled_stats.malformed + doubled_stats.cut_short + doubled_stats.bad_checksum, 0u);
  EXPECT_EQ(doubled_stats.noise_bytes, 0u);
}

TEST_F(nmea_quirks_files, WholeSentencesWithoutChecksumAreUsedAsByGpsd) {
  NmeaStats stats;
  expectKnownFixes(readLog("no_checksums", receiverLog({"$", false}), stats));
  EXPECT_EQ(stats.sentences_used, 10u);
  EXPECT_EQ(stats.without_checksum, 10u);
  EXPECT_EQ(stats.cut_short, 0u);
}

// gpsd drops the same two: the GGA for its missing fields, the last RMC for its missing line end.
TEST_F(nmea_quirks_files, SentencesWithoutChecksumCutShortAreRefused) {
  std::string text;
  for (size_t i = 0; i < kKnown.size(); ++i) {
    const std::string gga = ggaBody(kKnown[i]), rmc = rmcBody(kKnown[i]);
    if (i == 1) {
      text += "$" + gga.substr(0, gga.find(",21.6,") + 3) + "\r\n";  // cut in the altitude: 9 of 14 fields
    } else {
      text += sentence(gga, {"$", false});
    }
    text += i + 1 == kKnown.size() ? "$" + rmc : sentence(rmc, {"$", false});  // the log ends without a line end
  }
  NmeaStats stats;
  const auto fixes = readLog("cut_short", text, stats);
  ASSERT_EQ(fixes.size(), kKnown.size());
  EXPECT_EQ(stats.cut_short, 2u);
  EXPECT_EQ(stats.sentences_used, 8u);
  // Epoch 1 has its position and kind from the RMC and no altitude, as gpsd's report has none.
  EXPECT_NEAR(fixes[1].latitude_deg, 51 + 20.1245 / 60.0, 1e-12);
  EXPECT_TRUE(std::isnan(fixes[1].altitude_msl_m));
  EXPECT_EQ(fixes[1].kind, SolutionKind::kDgps);
  // The last epoch has the GGA's position and the date carried forward.
  EXPECT_DOUBLE_EQ(fixes[4].stamp_s, kApril2nd2024_s + timeOfDay_s(kKnown[4].hhmmss));
  EXPECT_DOUBLE_EQ(fixes[4].altitude_msl_m, 21.9);
  EXPECT_TRUE(std::isnan(fixes[4].speed_mps));
}

TEST_F(nmea_quirks_files, ASentenceCutByTheNextDollarSpoilsOnlyItself) {
  std::string text = receiverLog();
  const std::string second_gga = sentence(ggaBody(kKnown[1]));
  text.replace(text.find(second_gga), second_gga.size(), second_gga.substr(0, 40));  // the rest lost, no line end
  NmeaStats stats;
  const auto fixes = readLog("cut_by_dollar", text, stats);
  ASSERT_EQ(fixes.size(), kKnown.size());
  EXPECT_EQ(stats.cut_short, 1u);
  EXPECT_EQ(stats.sentences_used, 9u);
  EXPECT_NEAR(fixes[1].latitude_deg, 51 + 20.1245 / 60.0, 1e-12);  // from the RMC on the same line
}

TEST_F(nmea_quirks_files, ProprietarySentencesAreUnsupportedAndLeaveTheEpochAlone) {
  // A u-blox position of another time and place, Garmin error estimates, an ST version reply.
  const std::string proprietary =
      sentence("PUBX,00,081350.00,4717.113210,N,00833.915187,E,546.589,G3,2.1,2.0,0.007,77.52,0.007,,0.92,1.19,"
               "0.77,9,0,0") +
      sentence("PGRME,15.0,M,45.0,M,25.0,M") + sentence("PSTMVER,GNSSLIB_8.4.18.25_ARM");
  NmeaStats stats;
  expectKnownFixes(readLog("proprietary", receiverLog({}, proprietary), stats));
  EXPECT_EQ(stats.unsupported, 3u * 10u);
  EXPECT_EQ(stats.sentences_used, 10u);
}

// --- binary frames in the stream ---

// A whole, valid sentence of another time and place: if a frame's bytes leaked, it would show as a fix.
const std::string kDecoyGga = sentence("GPGGA,000001.00,0000.0000,N,00000.0000,E,1,04,9.9,0.0,M,0.0,M,,");

// Raw measurements (UBX-RXM-RAWX: 16 header bytes, 0 measurements, then the decoy where measurements go) and
// an RTCM 3 message (1077's number, then the decoy), with '\n' and '$' bytes; then an empty poll (CFG-PRT).
// (A NAV-PVT would not do for gpsd: it takes its fields as a fix of their own.)
std::string binaryFrames() {
  std::string rawx(16, '\0');
  rawx += "\n$\r\n" + kDecoyGga;
  const std::string msm = "\x43\x50\n$\r\n" + kDecoyGga;
  return ubxFrame(0x02, 0x15, rawx) + rtcm3Frame(msm) + ubxFrame(0x06, 0x00, "");
}

TEST_F(nmea_quirks_files, UbxAndRtcm3FramesAreSkippedByTheirLengthAndCounted) {
  const std::string frames = binaryFrames();
  NmeaStats stats;
  expectKnownFixes(readLog("binary_frames", receiverLog({}, frames), stats));
  EXPECT_EQ(stats.binary_frames, 3u * 10u);
  EXPECT_EQ(stats.binary_bytes, frames.size() * 10u);
  EXPECT_EQ(stats.sentences_used, 10u);
  EXPECT_EQ(stats.malformed + stats.cut_short + stats.bad_checksum + stats.noise_bytes, 0u);
  EXPECT_EQ(stats.lines, 10u);
}

TEST_F(nmea_quirks_files, FramesCutAcrossReadsAreStillSkipped) {
  const std::string stream = receiverLog({"$$", true}, binaryFrames());
  NmeaParser parser;
  std::vector<GnssFix> fixes;
  for (size_t at = 0, chunk = 1; at < stream.size(); at += chunk, chunk = chunk % 7 + 1)
    parser.feedBytes(std::string_view(stream).substr(at, chunk), fixes);
  parser.finish(fixes);
  expectKnownFixes(fixes);
  EXPECT_EQ(parser.stats().binary_frames, 3u * 10u);
}

// gpsd would skip the claimed 200 bytes and lose the RMC after the frame; we keep it.
TEST_F(nmea_quirks_files, AFrameThatDoesNotCheckIsNoiseAndSwallowsNothing) {
  std::string broken = ubxFrame(0x01, 0x07, std::string(10, 'x'));
  broken[4] = static_cast<char>(200);  // the length claims 200 payload bytes: the checksum no longer holds
  std::string text = receiverLog();
  const std::string first_rmc = sentence(rmcBody(kKnown[0]));
  text.insert(text.find(first_rmc), broken);
  NmeaStats stats;
  expectKnownFixes(readLog("broken_frame", text, stats));
  EXPECT_EQ(stats.binary_frames, 0u);
  EXPECT_EQ(stats.noise_bytes, broken.size());
  EXPECT_EQ(stats.sentences_used, 10u);
}

TEST_F(nmea_quirks_files, AFrameCutByTheEndOfTheStreamIsNoise) {
  const std::string frame = ubxFrame(0x01, 0x07, std::string(92, '\0'));
  NmeaStats stats;
  expectKnownFixes(readLog("frame_at_end", receiverLog() + frame.substr(0, 50), stats));
  EXPECT_EQ(stats.binary_frames, 0u);
  EXPECT_EQ(stats.malformed, 1u);  // the 50 bytes as a last line that holds no sentence
}

}  // namespace
}  // namespace rivermap::nmea
