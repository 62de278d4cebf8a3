// The decoder on hand-built packets, against truths computed here from the manuals and the geometry: where a
// return at a known azimuth, elevation and distance must land, when each laser fires, how dual returns and
// sweep boundaries come out, and that malformed packets are refused and counted.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shared/velodyne/velodyne_decoder.hpp"
#include "tests/support/velodyne_packets.hpp"

namespace rivermap::velodyne {
namespace {

using fake::DataPacketSpec;
using fake::dataPacket;

constexpr double kDeg = M_PI / 180.0;

std::vector<Sweep> decode(VelodyneModel model, const VelodyneCalibration& calibration,
                          const std::vector<fake::Bytes>& packets, DecoderSettings settings = {},
                          double packet_period_s = 1.327104e-3, DecoderStats* stats = nullptr) {
  VelodyneDecoder decoder(model, calibration, settings);
  std::vector<Sweep> sweeps;
  for (size_t i = 0; i < packets.size(); ++i)
    decoder.addPacket(packets[i].data(), packets[i].size(), 100.0 + static_cast<double>(i) * packet_period_s, sweeps);
  decoder.finish(sweeps);
  if (stats) *stats = decoder.stats();
  return sweeps;
}

// Clockwise azimuth of a point in the ROS frame (x forward, y left) [deg].
double azimuthOf(const io::LidarPoint& p) { return std::atan2(-p.y, p.x) / kDeg; }

TEST(velodyne_VelodyneDecoder, ReturnLandsAtItsAzimuthElevationAndRange) {
  DataPacketSpec spec;
  spec.azimuth0 = 9000;  // 90 deg clockwise: the sensor's right, -y
  DecoderSettings settings;
  settings.azimuth = AzimuthModel::kPerFiringSequence;
  const auto sweeps = decode(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16), {dataPacket(spec)}, settings);
  ASSERT_EQ(sweeps.size(), 1u);
  ASSERT_EQ(sweeps[0].cloud.size(), 384u);
  const auto& p = sweeps[0].cloud[1];  // block 0, channel 1 = laser 1 at +1 deg, 5000 x 2 mm = 10 m
  EXPECT_NEAR(p.x, 0.0, 1e-5);
  EXPECT_NEAR(p.y, -10.0 * std::cos(1 * kDeg), 1e-5);
  EXPECT_NEAR(p.z, 10.0 * std::sin(1 * kDeg), 1e-5);
  EXPECT_EQ(p.ring, 8);  // +1 deg is the ninth beam from the bottom
  EXPECT_EQ(p.intensity, 100.f);
}

TEST(velodyne_VelodyneDecoder, EachLaserAtTheAzimuthOfItsFiringTime) {
  DataPacketSpec spec;
  spec.azimuth0 = 9000;
  spec.step = 40;  // 0.4 deg per 110.592 us block
  const auto sweeps = decode(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16), {dataPacket(spec)});
  const auto& cloud = sweeps.at(0).cloud;
  EXPECT_NEAR(azimuthOf(cloud[0]), 90.0, 1e-4);
  EXPECT_NEAR(azimuthOf(cloud[15]), 90.0 + 0.4 * (15 * 2.304) / 110.592, 1e-4);
  EXPECT_NEAR(azimuthOf(cloud[31]), 90.0 + 0.4 * (55.296 + 15 * 2.304) / 110.592, 1e-4);
  EXPECT_NEAR(azimuthOf(cloud[32]), 90.4, 1e-4);  // block 1
}

TEST(velodyne_VelodyneDecoder, CalibrationOffsetsAsTheRosModel) {
  VelodyneCalibration calibration = nominalCalibration(VelodyneModel::kVlp16);
  auto& laser = calibration.lasers[0];
  laser.vert_correction_rad = 10 * kDeg;
  laser.dist_correction_m = 0.05;
  laser.vert_offset_correction_m = 0.1;
  laser.horiz_offset_correction_m = 0.02;
  calibration.lasers[2].rot_correction_rad = 2 * kDeg;
  DataPacketSpec spec;
  spec.azimuth0 = 0;
  const auto sweeps = decode(VelodyneModel::kVlp16, calibration, {dataPacket(spec)});
  const auto& p = sweeps.at(0).cloud[0];
  // At azimuth 0 the laser's origin sits h to the left and vo above the sensor's; the beam leaves at 10 deg.
  const double d = 10.05;
  EXPECT_NEAR(p.x, d * std::cos(10 * kDeg) - 0.1 * std::sin(10 * kDeg), 1e-5);
  EXPECT_NEAR(p.y, 0.02, 1e-5);
  EXPECT_NEAR(p.z, d * std::sin(10 * kDeg) + 0.1 * std::cos(10 * kDeg), 1e-5);
  // rot_correction is subtracted from the clockwise azimuth: +2 deg points 2 deg to the left (counter-clockwise).
  const auto& q = sweeps.at(0).cloud[2];
  const double firing_deg = 0.4 * (2 * 2.304) / 110.592;
  EXPECT_NEAR(std::atan2(q.y, q.x) / kDeg, 2.0 - firing_deg, 1e-4);
}

struct TimingCase {
  VelodyneModel model;
  int block, channel;
  double offset_us;  ///< from the manuals' timing tables
};

class velodyne_VelodyneTiming : public ::testing::TestWithParam<TimingCase> {};

TEST_P(velodyne_VelodyneTiming, PointTimeIsTheManualsFiringOffset) {
  const auto c = GetParam();
  DataPacketSpec spec;
  spec.step = 20;
  const auto sweeps = decode(c.model, nominalCalibration(c.model), {dataPacket(spec)});
  const auto& cloud = sweeps.at(0).cloud;
  ASSERT_EQ(cloud.size(), 384u);
  EXPECT_NEAR(cloud[static_cast<size_t>(c.block * 32 + c.channel)].t * 1e6, c.offset_us, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Manuals, velodyne_VelodyneTiming,
                         ::testing::Values(TimingCase{VelodyneModel::kVlp16, 1, 17, 55.296 * 3 + 2.304},
                                           TimingCase{VelodyneModel::kVlp16, 11, 31, 55.296 * 23 + 2.304 * 15},
                                           TimingCase{VelodyneModel::kVlp32c, 1, 5, 55.296 + 2.304 * 2},
                                           TimingCase{VelodyneModel::kVlp32c, 11, 31, 55.296 * 11 + 2.304 * 15},
                                           TimingCase{VelodyneModel::kHdl32e, 2, 5, 46.08 * 2 + 1.152 * 5},
                                           TimingCase{VelodyneModel::kHdl32e, 11, 31, 46.08 * 11 + 1.152 * 31}));

// Dual: even blocks hold the last return (10 m), odd blocks the strongest; odd channels have a stronger return
// at 8 m, even channels repeat the last one.
DataPacketSpec dualSpec() {
  DataPacketSpec spec;
  spec.mode = 0x39;
  spec.distance = [](int block, int channel) {
    return std::uint16_t(block % 2 == 1 && channel % 2 == 1 ? 4000 : 5000);
  };
  spec.reflectivity = [](int block, int channel) { return std::uint8_t(block % 2 == 1 && channel % 2 == 1 ? 200 : 100); };
  return spec;
}

double range(const io::LidarPoint& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

TEST(velodyne_VelodyneDecoder, DualReturns) {
  const auto calibration = nominalCalibration(VelodyneModel::kVlp16);
  DecoderStats stats;
  DecoderSettings both;
  auto sweeps = decode(VelodyneModel::kVlp16, calibration, {dataPacket(dualSpec())}, both, 6.63552e-4, &stats);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].return_mode, ReturnMode::kDual);
  EXPECT_EQ(sweeps[0].cloud.size(), 6u * 32 + 6 * 16);  // 6 firings x 32 lasers, + the 16 differing per firing
  EXPECT_EQ(stats.duplicate_dual, 6u * 16);
  EXPECT_NEAR(sweeps[0].cloud[2].t * 1e6, 2.304, 1e-3);  // laser 1 of the first firing, after its twin
  // The second firing (blocks 2 and 3) starts two sequences later: dual packets hold half the firings.
  size_t second_firing = 0;
  while (sweeps[0].cloud[second_firing].t < 100e-6) ++second_firing;
  EXPECT_NEAR(sweeps[0].cloud[second_firing].t * 1e6, 110.592, 1e-3);

  DecoderSettings last;
  last.dual = DualReturns::kLast;
  sweeps = decode(VelodyneModel::kVlp16, calibration, {dataPacket(dualSpec())}, last);
  ASSERT_EQ(sweeps.at(0).cloud.size(), 192u);
  for (const auto& p : sweeps[0].cloud) EXPECT_NEAR(range(p), 10.0, 1e-5);

  DecoderSettings strongest;
  strongest.dual = DualReturns::kStrongest;
  sweeps = decode(VelodyneModel::kVlp16, calibration, {dataPacket(dualSpec())}, strongest);
  ASSERT_EQ(sweeps.at(0).cloud.size(), 192u);
  EXPECT_NEAR(range(sweeps[0].cloud[1]), 8.0, 1e-5);
  EXPECT_NEAR(range(sweeps[0].cloud[0]), 10.0, 1e-5);
}

TEST(velodyne_VelodyneDecoder, SweepsSplitAtTheAzimuthWrap) {
  std::vector<fake::Bytes> packets;
  for (int k = 0; k < 5; ++k) {
    DataPacketSpec spec;
    spec.azimuth0 = static_cast<std::uint16_t>(35000 + 480 * k) % 36000;
    spec.stamp_us = static_cast<std::uint32_t>(k * 1327);
    packets.push_back(dataPacket(spec));
  }
  const double period_s = 1.327104e-3;
  DecoderSettings settings;
  settings.azimuth = AzimuthModel::kPerFiringSequence;
  const auto sweeps = decode(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16), packets, settings, period_s);
  ASSERT_EQ(sweeps.size(), 2u);
  // Packet 2's block 0 is at 359.60 deg (and its second sequence at 359.80); block 1 at 0.00 starts the sweep.
  EXPECT_FALSE(sweeps[0].starts_at_cut);
  EXPECT_TRUE(sweeps[0].ends_at_cut);
  EXPECT_TRUE(sweeps[1].starts_at_cut);
  EXPECT_FALSE(sweeps[1].ends_at_cut);
  EXPECT_EQ(sweeps[0].cloud.size(), 25u * 32);
  EXPECT_EQ(sweeps[1].cloud.size(), 5u * 384 - 25 * 32);
  EXPECT_NEAR(sweeps[0].stamp_s, 100.0, 1e-9);
  EXPECT_NEAR(sweeps[1].stamp_s, 100.0 + 2 * period_s + 110.592e-6, 1e-9);
  EXPECT_NEAR(sweeps[0].coverage_deg, 9.8, 1e-6);  // 350.00 .. 359.80
  EXPECT_EQ(sweeps[0].packets, 3u);
  EXPECT_EQ(sweeps[1].packets, 3u);
  float previous = -1.f;
  for (const auto& p : sweeps[1].cloud) {
    EXPECT_GE(p.t, previous);
    previous = p.t;
  }
  EXPECT_FLOAT_EQ(sweeps[1].cloud.front().t, 0.f);
}

TEST(velodyne_VelodyneDecoder, MalformedPacketsAreRefusedAndCounted) {
  VelodyneDecoder decoder(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16));
  std::vector<Sweep> sweeps;
  fake::Bytes good = dataPacket({});
  fake::Bytes short_packet(good.begin(), good.begin() + 1000);
  EXPECT_EQ(decoder.addPacket(short_packet.data(), short_packet.size(), 0.0, sweeps), PacketStatus::kWrongSize);
  fake::Bytes bad_flag = good;
  fake::put16(bad_flag, 500, 0xDDFF);  // block 5: an HDL-64 upper-block flag
  EXPECT_EQ(decoder.addPacket(bad_flag.data(), bad_flag.size(), 0.0, sweeps), PacketStatus::kBadBlockFlag);
  fake::Bytes bad_mode = good;
  bad_mode[1204] = 0x00;
  EXPECT_EQ(decoder.addPacket(bad_mode.data(), bad_mode.size(), 0.0, sweeps), PacketStatus::kUnknownReturnMode);
  fake::Bytes other_product = good;
  other_product[1205] = 0x21;  // early VLP-16 firmware says HDL-32E
  EXPECT_EQ(decoder.addPacket(other_product.data(), other_product.size(), 0.0, sweeps), PacketStatus::kDecoded);
  decoder.finish(sweeps);
  const auto& stats = decoder.stats();
  EXPECT_EQ(stats.wrong_size, 1u);
  EXPECT_EQ(stats.bad_block_flag, 1u);
  EXPECT_EQ(stats.unknown_return_mode, 1u);
  EXPECT_EQ(stats.product_mismatch, 1u);
  EXPECT_EQ(stats.packets, 1u);
  ASSERT_EQ(sweeps.size(), 1u);
  EXPECT_EQ(sweeps[0].cloud.size(), 384u);
}

TEST(velodyne_VelodyneDecoder, NoReturnAndRangeLimitsDropPoints) {
  DataPacketSpec spec;
  spec.distance = [](int, int channel) { return std::uint16_t(channel == 3 ? 0 : channel == 4 ? 100 : 5000); };
  DecoderSettings settings;
  settings.min_range_m = 0.5;  // channel 4 is at 0.2 m
  DecoderStats stats;
  const auto sweeps = decode(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16), {dataPacket(spec)},
                             settings, 1e-3, &stats);
  EXPECT_EQ(sweeps.at(0).cloud.size(), 384u - 24);
  EXPECT_EQ(stats.no_return, 12u);
  EXPECT_EQ(stats.out_of_range, 12u);
}

TEST(velodyne_VelodyneModel, PacketRatesAsTheManuals) {
  EXPECT_NEAR(packetRate_hz(VelodyneModel::kVlp16, false), 754, 1);   // VLP-16 manual: ~754 packets/s
  EXPECT_NEAR(packetRate_hz(VelodyneModel::kVlp16, true), 1508, 1);
  EXPECT_NEAR(packetRate_hz(VelodyneModel::kVlp32c, false), 1507, 1);
  EXPECT_NEAR(packetRate_hz(VelodyneModel::kHdl32e, false), 1808, 1);  // HDL-32E manual: ~1808 packets/s
  EXPECT_EQ(parseVelodyneModel("vlp-32c"), VelodyneModel::kVlp32c);
  EXPECT_EQ(parseVelodyneModel("HDL32E"), VelodyneModel::kHdl32e);
  EXPECT_FALSE(parseVelodyneModel("VLP-64"));
}

}  // namespace
}  // namespace rivermap::velodyne
