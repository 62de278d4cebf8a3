#pragma once
// A stream played `loops` times back to back, each time `period_s` later, on a clock that runs on: the record
// stamps, the Velodyne packets' own stamps (microseconds past the hour, data and position packets) and the
// UTC in the NMEA sentences (the GNSS log's lines, the $GPRMC a position packet echoes) are all moved, so a
// live client sees one long recording (rivermap-replay --loops: an hour of the live path from a short pass).
// The place does not loop with the time: at each new loop the boat is back where the recording started.
#include <functional>
#include <memory>
#include <string>

#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

class LoopedStream : public MessageStream {
 public:
  using Opener = std::function<std::unique_ptr<MessageStream>()>;
  /// `open` gives the stream from its start (called once per loop).
  LoopedStream(Opener open, std::size_t loops, double period_s);

  bool next(TimedMessage& out) override;
  /// Only before the first loop ends (--from lies in it).
  void seekBefore(double stamp_s) override;

 private:
  void shift(TimedMessage& message, double shift_s);

  Opener open_;
  std::size_t loops_, loop_ = 0;
  double period_s_;
  std::unique_ptr<MessageStream> stream_;
  std::string line_;  ///< a shifted NMEA line (the message points into it)
};

/// The span every stream must fit in: from the earliest first stamp to the latest last one of `opened`
/// (read through once), plus `gap_s`, rounded up to a whole second.
double loopPeriod_s(const std::vector<LoopedStream::Opener>& opened, double gap_s);

}  // namespace rivermap::replay
