#pragma once
// A GNSS receiver's NMEA log as a stream of lines, each ended by CR LF as a receiver sends them and stamped by
// readStampedNmeaLines (its own time of day on the log's date), plus the receiver's output latency.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

class NmeaStream : public MessageStream {
 public:
  /// Reads the whole log (a few MB per hour); throws InputError naming the file (readStampedNmeaLines).
  /// `latency_s`: each line goes out this long after its epoch's time, as a receiver sends an epoch once it
  /// has computed it (50-150 ms on real receivers); the sentences keep their epoch time.
  explicit NmeaStream(const std::filesystem::path& log, double latency_s = 0.0);

  bool next(TimedMessage& out) override;
  void seekBefore(double stamp_s) override;
  std::size_t lines() const { return lines_.size(); }

 private:
  struct Line {
    double stamp_s;
    std::string bytes;  ///< with CR LF
  };
  std::vector<Line> lines_;
  std::size_t next_ = 0;
};

}  // namespace rivermap::replay
