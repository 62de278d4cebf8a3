#include "client/replay/fault_filter.hpp"

#include <cmath>
#include <cstdint>

namespace rivermap::replay {
namespace {

constexpr std::int64_t kHour_us = 3600LL * 1000000LL;
constexpr std::size_t kDataStampByte = 1200, kPositionStampByte = 198;

std::uint32_t readLe32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

void writeLe32(std::uint8_t* p, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

}  // namespace

std::uint32_t jumpedStamp_us(std::uint32_t us_past_hour, double jump_s) {
  const auto jump_us = static_cast<std::int64_t>(std::llround(jump_s * 1e6));
  const std::int64_t moved = (static_cast<std::int64_t>(us_past_hour) + jump_us % kHour_us + kHour_us) % kHour_us;
  return static_cast<std::uint32_t>(moved);
}

FaultFilter::FaultFilter(const FaultSettings& faults, const std::string& stream, std::size_t stream_index)
    : drop_fraction_(stream == kGnssStreamName ? 0.0 : faults.drop_fraction), random_(faults.seed, 2 * stream_index) {
  for (const auto& silence : faults.silences)
    if (silence.stream == stream) silences_.push_back(silence);
  for (const auto& jump : faults.clock_jumps)
    if (jump.lidar == stream) jumps_.push_back(jump);
}

bool FaultFilter::silent(double playback_s) const {
  for (const auto& silence : silences_)
    if (playback_s >= silence.from_s && playback_s < silence.to_s) return true;
  return false;
}

// Jumps add up: a second jump later in the replay moves the clock again.
void FaultFilter::jumpClock(TimedMessage& message, double playback_s) {
  double jump_s = 0.0;
  for (const auto& jump : jumps_)
    if (playback_s >= jump.at_s) jump_s += jump.jump_s;
  if (jump_s == 0.0) return;
  const std::size_t at = message.kind == MessageKind::kLidarData ? kDataStampByte : kPositionStampByte;
  if (message.size < at + 4) return;
  writeLe32(message.data + at, jumpedStamp_us(readLe32(message.data + at), jump_s));
  ++clock_jumped_;
}

Verdict FaultFilter::judge(TimedMessage& message, double playback_s) {
  // One draw per data packet, silenced or not, so that a silence does not change which packets drop later.
  const bool drop = message.kind == MessageKind::kLidarData && random_.chance(drop_fraction_);
  if (silent(playback_s)) return Verdict::kSilenced;
  if (drop) return Verdict::kDropped;
  if (message.kind != MessageKind::kNmeaLine) jumpClock(message, playback_s);
  return Verdict::kSend;
}

}  // namespace rivermap::replay
