#pragma once
// The two UDP payloads a Velodyne sends (VLP-16 / VLP-32C / HDL-32E manuals), little-endian:
//   data packet, 1206 bytes, port 2368: 12 blocks of 100 bytes {flag 0xFFEE, azimuth uint16 [0.01 deg],
//     32 x {distance uint16 [distance resolution], reflectivity uint8}}, then the timestamp uint32 [us past the
//     hour], the return mode byte and the product id byte.
//   position packet, 512 bytes, port 8308: timestamp uint32 at byte 198, PPS status at 202, and the NMEA
//     sentence ($GPRMC) the sensor received from its GNSS, NUL-padded, from byte 206.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace rivermap::velodyne {

constexpr std::size_t kDataPacketSize = 1206;
constexpr std::size_t kPositionPacketSize = 512;
constexpr std::uint16_t kDataPort = 2368;
constexpr std::uint16_t kPositionPort = 8308;
constexpr int kBlocksPerPacket = 12;
constexpr int kChannelsPerBlock = 32;
constexpr std::uint16_t kBlockFlag = 0xEEFF;  ///< bytes FF EE read little-endian
constexpr std::uint16_t kAzimuthUnits = 36000;  ///< azimuth counts per turn

struct RawReturn {
  std::uint16_t distance = 0;  ///< in distance-resolution units; 0 = no return
  std::uint8_t reflectivity = 0;
};

struct RawBlock {
  std::uint16_t flag = 0;
  std::uint16_t azimuth = 0;  ///< 0.01 deg, clockwise seen from above, 0 = the sensor's front (+x)
  RawReturn returns[kChannelsPerBlock];
};

struct DataPacket {
  RawBlock blocks[kBlocksPerPacket];
  std::uint32_t stamp_us_past_hour = 0;
  std::uint8_t return_mode = 0;
  std::uint8_t product_id = 0;
};

/// nullopt unless `size` is exactly kDataPacketSize. Flags and modes are left for the decoder to judge.
std::optional<DataPacket> parseDataPacket(const std::uint8_t* data, std::size_t size);

enum class PpsStatus : std::uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3 };

struct PositionPacket {
  std::uint32_t stamp_us_past_hour = 0;
  PpsStatus pps = PpsStatus::kAbsent;
  std::string nmea;  ///< the sentence without NUL padding or line ending; empty when the sensor has no GNSS
};

/// nullopt unless `size` is exactly kPositionPacketSize.
std::optional<PositionPacket> parsePositionPacket(const std::uint8_t* data, std::size_t size);

/// The packets as the sensor sends them (what a simulated sensor writes): `out` receives exactly
/// kDataPacketSize / kPositionPacketSize bytes. The position packet's sentence gets CR LF and NUL padding; one
/// longer than the packet holds is cut.
void encodeDataPacket(const DataPacket& packet, std::uint8_t* out);
void encodePositionPacket(const PositionPacket& packet, std::uint8_t* out);

}  // namespace rivermap::velodyne
