// Captures: the real VLP-16 files (counts, sweeps, ranges, position packets, clock), and hand-made malformed
// captures written with libpcap's dump API: truncated files, wrong-size packets, other traffic, fragments,
// records cut by the snap length. Each is a clear error or a counted skip; none crashes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "shared/velodyne/velodyne_capture.hpp"
#include "tests/support/velodyne_packets.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::velodyne {
namespace {

namespace fs = std::filesystem;
const std::string kVelodyne = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/";

VelodyneCalibration vlp16Calibration() {
  return readVelodyneCalibration(kVelodyne + "params/VLP16db.yaml", VelodyneModel::kVlp16);
}

double range(const io::LidarPoint& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

struct RealCase {
  const char* file;
  size_t data_packets, position_packets, points, first_sweep_points;
  double min_range_m, max_range_m;
};

class velodyne_RealCapture : public ::testing::TestWithParam<RealCase> {};

// Truths from an independent reading of the files (Python struct over the pcap records): 84 data packets of
// 12 x 32 returns, one azimuth wrap each; every non-zero distance x 2 mm inside [min, max].
TEST_P(velodyne_RealCapture, CountsSweepsAndRanges) {
  const auto c = GetParam();
  CaptureResult result;
  const auto sweeps = readVelodyneSweeps(kVelodyne + c.file, VelodyneModel::kVlp16, vlp16Calibration(), {}, &result);
  EXPECT_EQ(result.source.data_packets, c.data_packets);
  EXPECT_EQ(result.source.position_packets, c.position_packets);
  EXPECT_EQ(result.source.wrong_size + result.source.other_traffic + result.pcap.not_udp, 0u);
  EXPECT_EQ(result.decoder.returns, c.data_packets * 384);
  EXPECT_EQ(result.decoder.points, c.points);
  ASSERT_EQ(sweeps.size(), 2u);  // capture start .. wrap .. capture end: about 1.1 turns
  EXPECT_FALSE(sweeps[0].starts_at_cut);
  EXPECT_TRUE(sweeps[0].ends_at_cut);
  EXPECT_TRUE(sweeps[1].starts_at_cut);
  EXPECT_EQ(sweeps[0].cloud.size(), c.first_sweep_points);
  EXPECT_EQ(sweeps[0].cloud.size() + sweeps[1].cloud.size(), c.points);
  EXPECT_NEAR(sweeps[0].coverage_deg + sweeps[1].coverage_deg, 403, 3);  // 84 x 12 blocks x ~0.4 deg
  double min_range = 1e9, max_range = 0;
  for (const auto& sweep : sweeps) {
    for (const auto& p : sweep.cloud) {
      min_range = std::min(min_range, range(p));
      max_range = std::max(max_range, range(p));
      ASSERT_LE(p.ring, 15);
      ASSERT_GE(p.t, 0.f);
      ASSERT_LT(p.t, 0.1f);
    }
  }
  EXPECT_NEAR(min_range, c.min_range_m, 1e-4);
  EXPECT_NEAR(max_range, c.max_range_m, 1e-4);
  std::printf("[ %s ] sweeps of %zu and %zu points, ranges %.3f .. %.3f m\n", c.file, sweeps[0].cloud.size(),
              sweeps[1].cloud.size(), min_range, max_range);
}

INSTANTIATE_TEST_SUITE_P(Files, velodyne_RealCapture,
                         ::testing::Values(RealCase{"vlp16_example.pcap", 84, 0, 31630, 9895, 2.062, 19.920},
                                           RealCase{"vlp16_b.pcap", 84, 16, 19579, 5602, 2.430, 109.848}));

TEST(velodyne_RealCapture, PositionPacketsWithoutGnssGiveTheHostClock) {
  const auto survey = surveyVelodyneCapture(kVelodyne + "vlp16_b.pcap");
  EXPECT_EQ(survey.position_packets, 16u);
  EXPECT_FALSE(survey.pps_locked);
  EXPECT_TRUE(survey.position_nmea.empty());  // this sensor had no GNSS attached
  EXPECT_EQ(resolveClock(LidarClock::kAuto, survey), LidarClock::kHost);
  ASSERT_TRUE(survey.first_data_host_s);
  EXPECT_NEAR(*survey.first_data_host_s, 1415644617.383637, 1e-6);
}

TEST(velodyne_VelodyneClock, HourFromTheReferenceAndRollover) {
  // 596.380001 s past some hour; 11:15:00 UTC on 2018-05-03 is nearest to 11:09:56, 11:40:06 to 12:09:56.
  EXPECT_NEAR(nearestHourStamp_s(596380001u, 1525345200.0 + 900.0), 1525345200.0 + 596.380001, 1e-6);
  EXPECT_NEAR(nearestHourStamp_s(596380001u, 1525347606.0), 1525348800.0 + 596.380001, 1e-6);
  EXPECT_NEAR(nearestHourStamp_s(3599000000u, 1525345200.0 + 5.0), 1525345200.0 - 1.0, 1e-6);  // just before the hour
  VelodyneClock utc(LidarClock::kGnss, 1525345200.0 + 3599.0);
  EXPECT_NEAR(utc.stamp_s(3599500000u, 0.0), 1525345200.0 + 3599.5, 1e-6);
  EXPECT_NEAR(utc.stamp_s(200000u, 0.0), 1525345200.0 + 3600.2, 1e-6);  // the counter rolled over
  VelodyneClock host(LidarClock::kHost, 0.0);
  EXPECT_NEAR(host.stamp_s(1000000u, 5000.25), 5000.25, 1e-9);
  EXPECT_NEAR(host.stamp_s(1500000u, 7777.0), 5000.75, 1e-9);  // sensor deltas, not the host's jitter
}

TEST(velodyne_VelodyneClock, HourReferenceRule) {
  CaptureSurvey survey;
  survey.first_data_host_s = 1000.0;
  EXPECT_EQ(*hourReference_s(survey, std::nullopt), 1000.0);
  EXPECT_EQ(*hourReference_s(survey, TimeSpan{5000.0, 9000.0}), 5000.0);  // the host clock was off: into the log
  EXPECT_EQ(*hourReference_s(survey, TimeSpan{500.0, 9000.0}), 1000.0);
  survey.rmc_stamp_s = 42.0;
  EXPECT_EQ(*hourReference_s(survey, TimeSpan{5000.0, 9000.0}), 42.0);  // the sensor's own RMC wins
  survey.pps_locked = true;
  EXPECT_EQ(resolveClock(LidarClock::kAuto, survey), LidarClock::kGnss);
  EXPECT_EQ(resolveClock(LidarClock::kHost, survey), LidarClock::kHost);
}

class velodyne_MalformedCapture : public rivermap::test::TempDirTest {};

TEST_F(velodyne_MalformedCapture, OtherTrafficWrongSizesFragmentsAndSnappedRecordsAreCounted) {
  const fs::path file = path("mixed.pcap");
  {
    fake::PcapWriter writer(file);
    fake::DataPacketSpec spec;
    writer.frame(1.0, fake::udpFrame(2368, fake::dataPacket(spec)));
    fake::Bytes arp(42, 0);
    arp[12] = 0x08, arp[13] = 0x06;
    writer.frame(1.001, arp);
    fake::Bytes tcp = fake::udpFrame(80, fake::Bytes(20, 0));
    tcp[23] = 6;  // TCP
    writer.frame(1.002, tcp);
    writer.frame(1.003, fake::udpFrame(53, fake::Bytes(40, 1)));          // DNS
    writer.frame(1.004, fake::udpFrame(2368, fake::Bytes(1000, 0)));      // wrong size on the data port
    writer.frame(1.005, fake::udpFrame(8308, fake::Bytes(100, 0)));       // wrong size on the position port
    writer.frame(1.006, fake::udpFrame(2368, fake::dataPacket(spec), 0x2000));  // a fragment
    writer.frame(1.007, fake::udpFrame(2368, fake::dataPacket(spec)), 600);     // cut by the snap length
    spec.azimuth0 = 480;
    spec.stamp_us = 1327;
    writer.frame(1.008, fake::udpFrame(2368, fake::dataPacket(spec)));
  }
  CaptureResult result;
  const auto sweeps = readVelodyneSweeps(file, VelodyneModel::kVlp16, vlp16Calibration(), {}, &result);
  EXPECT_EQ(result.pcap.records, 9u);
  EXPECT_EQ(result.pcap.not_udp, 2u);
  EXPECT_EQ(result.pcap.fragments, 1u);
  EXPECT_EQ(result.pcap.truncated_records, 1u);
  EXPECT_EQ(result.source.other_traffic, 1u);
  EXPECT_EQ(result.source.wrong_size, 2u);
  EXPECT_EQ(result.source.data_packets, 2u);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].cloud.size(), 768u);
}

TEST_F(velodyne_MalformedCapture, TruncatedFileKeepsWhatCameBefore) {
  const fs::path file = path("cut.pcap");
  fs::copy_file(kVelodyne + "vlp16_example.pcap", file);
  // 24-byte file header, then records of 16 + 1248 bytes: cut inside record 41.
  fs::resize_file(file, 24 + 40 * 1264 + 700);
  CaptureResult result;
  const auto sweeps = readVelodyneSweeps(file, VelodyneModel::kVlp16, vlp16Calibration(), {}, &result);
  EXPECT_TRUE(result.pcap.file_truncated);
  EXPECT_CONTAINS(result.pcap.file_error, "truncated");
  EXPECT_EQ(result.source.data_packets, 40u);
  EXPECT_EQ(result.decoder.packets, 40u);
  EXPECT_FALSE(sweeps.empty());
  fs::resize_file(file, 30);  // inside the first record header
  readVelodyneSweeps(file, VelodyneModel::kVlp16, vlp16Calibration(), {}, &result);
  EXPECT_TRUE(result.pcap.file_truncated);
  EXPECT_EQ(result.source.data_packets, 0u);
}

TEST_F(velodyne_MalformedCapture, NotACaptureIsAnErrorNamingTheFile) {
  const auto text = writeText("notes.pcap", "these are not packets\n");
  EXPECT_CONTAINS(rivermap::test::errorOf([&] { surveyVelodyneCapture(text); }), "notes.pcap: cannot read as a pcap capture");
  EXPECT_CONTAINS(rivermap::test::errorOf([&] { surveyVelodyneCapture(path("absent.pcap")); }), "absent.pcap");
  const auto empty = writeText("empty.pcap", "");
  EXPECT_CONTAINS(rivermap::test::errorOf([&] { surveyVelodyneCapture(empty); }), "empty.pcap: cannot read as a pcap capture");
}

}  // namespace
}  // namespace rivermap::velodyne
