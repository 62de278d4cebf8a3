#include "shared/velodyne/velodyne_packet.hpp"

#include <algorithm>

namespace rivermap::velodyne {
namespace {

constexpr std::size_t kBlockSize = 100;
constexpr std::size_t kStampOffset = 1200;
constexpr std::size_t kPositionStampOffset = 198;
constexpr std::size_t kPpsOffset = 202;
constexpr std::size_t kNmeaOffset = 206;

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFF);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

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

void encodeDataPacket(const DataPacket& packet, std::uint8_t* out) {
  for (int b = 0; b < kBlocksPerPacket; ++b) {
    std::uint8_t* block = out + b * kBlockSize;
    put16(block, packet.blocks[b].flag);
    put16(block + 2, packet.blocks[b].azimuth);
    for (int c = 0; c < kChannelsPerBlock; ++c) {
      std::uint8_t* r = block + 4 + 3 * c;
      put16(r, packet.blocks[b].returns[c].distance);
      r[2] = packet.blocks[b].returns[c].reflectivity;
    }
  }
  put32(out + kStampOffset, packet.stamp_us_past_hour);
  out[kStampOffset + 4] = packet.return_mode;
  out[kStampOffset + 5] = packet.product_id;
}

void encodePositionPacket(const PositionPacket& packet, std::uint8_t* out) {
  std::fill(out, out + kPositionPacketSize, std::uint8_t{0});
  put32(out + kPositionStampOffset, packet.stamp_us_past_hour);
  out[kPpsOffset] = static_cast<std::uint8_t>(packet.pps);
  const std::string line = packet.nmea.empty() ? std::string() : packet.nmea + "\r\n";
  const std::size_t n = std::min(line.size(), kPositionPacketSize - kNmeaOffset);
  std::copy(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(n), out + kNmeaOffset);
}

}  // namespace rivermap::velodyne
