// What rivermap writes in Velodyne formats reads back through its own readers, byte for byte where it can:
// data and position packets (encode, then parse), a pcap capture (PcapWriter, then libpcap through PcapReader:
// stamps, addresses, ports, payloads, seeking by the recorded offsets), a calibration (write, then read).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/pcap_writer.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_packet.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::velodyne {
namespace {

namespace fs = std::filesystem;

TEST(velodyne_writer, PacketsEncodeAndParseBack) {
  std::mt19937 rng(3);
  DataPacket data{};
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    data.blocks[b].flag = kBlockFlag;
    data.blocks[b].azimuth = static_cast<std::uint16_t>(rng() % kAzimuthUnits);
    for (auto& r : data.blocks[b].returns) r = {static_cast<std::uint16_t>(rng()), static_cast<std::uint8_t>(rng())};
  }
  data.stamp_us_past_hour = 3599999999u;
  data.return_mode = 0x37;
  data.product_id = 0x28;
  std::uint8_t bytes[kDataPacketSize];
  encodeDataPacket(data, bytes);
  EXPECT_EQ(bytes[0], 0xFF);  // the block flag as the manuals print it: FF EE
  EXPECT_EQ(bytes[1], 0xEE);
  const auto parsed = parseDataPacket(bytes, sizeof(bytes));
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->stamp_us_past_hour, data.stamp_us_past_hour);
  EXPECT_EQ(parsed->product_id, 0x28);
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    EXPECT_EQ(parsed->blocks[b].azimuth, data.blocks[b].azimuth);
    for (int c = 0; c < kChannelsPerBlock; ++c) {
      EXPECT_EQ(parsed->blocks[b].returns[c].distance, data.blocks[b].returns[c].distance);
      EXPECT_EQ(parsed->blocks[b].returns[c].reflectivity, data.blocks[b].returns[c].reflectivity);
    }
  }
  PositionPacket position;
  position.stamp_us_past_hour = 123456789u;
  position.pps = PpsStatus::kLocked;
  position.nmea = "$GPRMC,030000.000,A,3541.4219,N,13947.9361,E,15.6,80.5,020424,,,R*63";
  std::uint8_t position_bytes[kPositionPacketSize];
  encodePositionPacket(position, position_bytes);
  EXPECT_EQ(position_bytes[206 + position.nmea.size()], '\r');
  EXPECT_EQ(position_bytes[kPositionPacketSize - 1], 0);
  const auto read = parsePositionPacket(position_bytes, sizeof(position_bytes));
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->stamp_us_past_hour, position.stamp_us_past_hour);
  EXPECT_EQ(read->pps, PpsStatus::kLocked);
  EXPECT_EQ(read->nmea, position.nmea);
}

class velodyne_pcap_writer : public test::TempDirTest {};

TEST_F(velodyne_pcap_writer, RecordsReadBackThroughLibpcapAndSeekByTheirOffsets) {
  const fs::path file = path("out.pcap");
  std::vector<std::uint64_t> offsets;
  {
    PcapWriter writer(file);
    UdpEndpoints endpoints;
    endpoints.destination_port = 2370;
    for (int i = 0; i < 50; ++i) {
      std::vector<std::uint8_t> payload(i % 2 ? kDataPacketSize : kPositionPacketSize, static_cast<std::uint8_t>(i));
      offsets.push_back(writer.offset());
      writer.write(1700000000.0 + 0.001337 * i, endpoints, payload.data(), payload.size());
    }
    EXPECT_FALSE(fs::exists(file));  // appears whole, on commit
    writer.commit();
  }
  PcapReader reader(file);
  UdpDatagram d;
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(reader.tell(), offsets[static_cast<std::size_t>(i)]);
    ASSERT_TRUE(reader.next(d)) << i;
    EXPECT_NEAR(d.capture_stamp_s, 1700000000.0 + 0.001337 * i, 1e-6);
    EXPECT_EQ(d.destination_port, 2370);
    EXPECT_EQ(d.source_ip, 0xC0A801C9u);
    EXPECT_EQ(d.size, i % 2 ? kDataPacketSize : kPositionPacketSize);
    EXPECT_EQ(d.payload[d.size - 1], static_cast<std::uint8_t>(i));
  }
  EXPECT_FALSE(reader.next(d));
  EXPECT_EQ(reader.stats().not_udp + reader.stats().fragments + reader.stats().truncated_records, 0u);
  reader.seek(offsets[37]);
  ASSERT_TRUE(reader.next(d));
  EXPECT_EQ(d.payload[0], 37);
  EXPECT_CONTAINS(test::errorOf([&] { reader.seek(offsets.back() + 1000000); }), "out.pcap");
}

TEST_F(velodyne_pcap_writer, AWriterThatIsNotCommittedLeavesNothing) {
  {
    PcapWriter writer(path("never.pcap"));
    const std::uint8_t byte = 1;
    writer.write(1.0, {}, &byte, 1);
  }
  EXPECT_TRUE(fs::is_empty(path("never.pcap").parent_path()));
}

TEST_F(velodyne_pcap_writer, ACalibrationWrittenReadsBackTheSame) {
  for (VelodyneModel model : {VelodyneModel::kVlp16, VelodyneModel::kVlp32c, VelodyneModel::kHdl32e}) {
    VelodyneCalibration written = nominalCalibration(model);
    written.lasers[3].dist_correction_m = 0.0123;
    written.lasers[5].vert_offset_correction_m = -0.0051;
    writeVelodyneCalibration(path("calibration.yaml"), written);
    const VelodyneCalibration read = readVelodyneCalibration(path("calibration.yaml"), model);
    EXPECT_DOUBLE_EQ(read.distance_resolution_m, written.distance_resolution_m);
    ASSERT_EQ(read.lasers.size(), written.lasers.size());
    for (std::size_t i = 0; i < read.lasers.size(); ++i) {
      EXPECT_DOUBLE_EQ(read.lasers[i].rot_correction_rad, written.lasers[i].rot_correction_rad);
      EXPECT_DOUBLE_EQ(read.lasers[i].vert_correction_rad, written.lasers[i].vert_correction_rad);
      EXPECT_DOUBLE_EQ(read.lasers[i].dist_correction_m, written.lasers[i].dist_correction_m);
      EXPECT_DOUBLE_EQ(read.lasers[i].vert_offset_correction_m, written.lasers[i].vert_offset_correction_m);
      EXPECT_EQ(read.lasers[i].ring, written.lasers[i].ring);
    }
  }
}

}  // namespace
}  // namespace rivermap::velodyne
