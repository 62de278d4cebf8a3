#include "client/replay/fault_filter.hpp"

namespace rivermap::replay {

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
  if (moveStamp(message.data, message.size, at, jump_s)) ++clock_jumped_;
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
