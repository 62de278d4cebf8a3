#pragma once
// The faults of one stream, applied to each message at its playback time: silence windows, random drops of
// LiDAR data packets, and the jump of the sensor clock (the uint32 microseconds past the hour at byte 1200 of
// a data packet, byte 198 of a position packet), rewritten in the message's buffer. The $GPRMC a position
// packet echoes keeps its own time: a sensor whose clock jumps still repeats what its receiver said.
#include <cstddef>
#include <string>
#include <vector>

#include "client/replay/fault_settings.hpp"
#include "client/replay/packet_stamp.hpp"
#include "client/replay/random_fraction.hpp"
#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

enum class Verdict { kSend, kDropped, kSilenced };

class FaultFilter {
 public:
  /// The faults in `faults` that name `stream`; `stream_index` seeds its own draws.
  FaultFilter(const FaultSettings& faults, const std::string& stream, std::size_t stream_index);

  Verdict judge(TimedMessage& message, double playback_s);
  std::size_t clockJumped() const { return clock_jumped_; }

 private:
  bool silent(double playback_s) const;
  void jumpClock(TimedMessage& message, double playback_s);

  double drop_fraction_;
  std::vector<SilenceWindow> silences_;
  std::vector<ClockJump> jumps_;
  RandomFraction random_;
  std::size_t clock_jumped_ = 0;
};

}  // namespace rivermap::replay
