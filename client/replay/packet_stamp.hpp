#pragma once
// A Velodyne packet's own stamp (microseconds past the hour, little-endian uint32) moved in place, wrapping at
// the hour: the replay's clock-jump fault and its loops (--loops) both move it.
#include <cstddef>
#include <cstdint>

namespace rivermap::replay {

constexpr std::size_t kDataStampByte = 1200, kPositionStampByte = 198;

/// `us_past_hour` moved by `jump_s`, wrapped into [0, 1 h).
std::uint32_t jumpedStamp_us(std::uint32_t us_past_hour, double jump_s);

/// The stamp at byte `at` of `packet` (of `size` bytes) moved by `jump_s`; false when the packet is too short.
bool moveStamp(std::uint8_t* packet, std::size_t size, std::size_t at, double jump_s);

}  // namespace rivermap::replay
