#include "client/sensors/velodyne_packet.hpp"

namespace rivermap::sensors {
namespace {

constexpr std::size_t kBlockSize = 100;
constexpr std::size_t kStampOffset = 1200;
constexpr std::size_t kPositionStampOffset = 198;
constexpr std::size_t kPpsOffset = 202;
constexpr std::size_t kNmeaOffset = 206;

std::uint16_t u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace

std::optional<DataPacket> parseDataPacket(const std::uint8_t* data, std::size_t size) {
  if (size != kDataPacketSize) return std::nullopt;
  DataPacket packet;
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    const std::uint8_t* block = data + b * kBlockSize;
    packet.blocks[b].flag = u16(block);
    packet.blocks[b].azimuth = u16(block + 2);
    for (int c = 0; c < kChannelsPerBlock; ++c) {
      const std::uint8_t* r = block + 4 + 3 * c;
      packet.blocks[b].returns[c] = {u16(r), r[2]};
    }
  }
  packet.stamp_us_past_hour = u32(data + kStampOffset);
  packet.return_mode = data[kStampOffset + 4];
  packet.product_id = data[kStampOffset + 5];
  return packet;
}

std::optional<PositionPacket> parsePositionPacket(const std::uint8_t* data, std::size_t size) {
  if (size != kPositionPacketSize) return std::nullopt;
  PositionPacket packet;
  packet.stamp_us_past_hour = u32(data + kPositionStampOffset);
  const std::uint8_t pps = data[kPpsOffset];
  packet.pps = pps <= 3 ? static_cast<PpsStatus>(pps) : PpsStatus::kError;
  for (std::size_t i = kNmeaOffset; i < kPositionPacketSize; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\0' || c == '\r' || c == '\n') break;
    packet.nmea += c;
  }
  return packet;
}

}  // namespace rivermap::sensors
