#include "client/replay/packet_stamp.hpp"

#include <cmath>

namespace rivermap::replay {

namespace {
constexpr std::int64_t kHour_us = 3600LL * 1000000LL;
}  // namespace

std::uint32_t jumpedStamp_us(std::uint32_t us_past_hour, double jump_s) {
  const auto jump_us = static_cast<std::int64_t>(std::llround(jump_s * 1e6));
  const std::int64_t moved = (static_cast<std::int64_t>(us_past_hour) + jump_us % kHour_us + kHour_us) % kHour_us;
  return static_cast<std::uint32_t>(moved);
}

bool moveStamp(std::uint8_t* packet, std::size_t size, std::size_t at, double jump_s) {
  if (size < at + 4) return false;
  std::uint8_t* p = packet + at;
  const std::uint32_t stamp = static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
                              static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
  const std::uint32_t moved = jumpedStamp_us(stamp, jump_s);
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(moved >> (8 * i));
  return true;
}

}  // namespace rivermap::replay
