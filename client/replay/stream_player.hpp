#pragma once
// Plays recorded streams as live ones: every stream's messages are merged in time order, each released at its
// stamp on the monotonic clock (Pacer: absolute deadlines, `rate` times real time), after the faults of its
// stream (FaultFilter; ReorderingStream for --reorder), to every sink of its stream.
//
// Playback time: a message stamped t plays at t - origin, origin = the earliest first stamp of all streams
// plus `from_s` (or, with align_starts, each stream's own first stamp plus `from_s`, for recordings whose clocks
// are unrelated). Messages before the origin are skipped; those after `duration_s` are not played.
#include <array>
#include <atomic>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "client/replay/fault_settings.hpp"
#include "client/replay/pacer.hpp"
#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

struct PlaySettings {
  double rate = 1.0;           ///< times real time (> 0)
  double start_after_s = 0.0;  ///< wall time before the first message, for a client to come up [s]
  double from_s = 0.0;         ///< stream time skipped at the start [s]
  /// Stream time played after from_s [s].
  double duration_s = std::numeric_limits<double>::infinity();
  bool align_starts = false;  ///< start every stream at playback time 0
  /// Unaligned streams whose first stamps lie farther apart are refused [s].
  double max_start_spread_s = 3600.0;
};

/// Throws InputError naming the option (--rate, --start-after, --from, --duration) of a value out of range.
void validatePlaySettings(const PlaySettings& play);

struct PlayedStream {
  std::string name;    ///< a LiDAR's name, or kGnssStreamName
  std::string source;  ///< what it reads (a file), for messages
  std::unique_ptr<MessageStream> stream;
  std::vector<MessageSink*> sinks;  ///< not owned; they outlive the player
};

struct StreamReport {
  std::string name, source, sinks;
  std::array<std::size_t, kMessageKinds> sent{};  ///< by MessageKind, delivered to every sink
  std::size_t skipped = 0;                        ///< read before the origin (--from; a seek reads fewer)
  std::size_t dropped = 0, silenced = 0, swapped = 0, clock_jumped = 0;  ///< faults
  std::size_t failed = 0;  ///< a sink could not deliver it
  std::size_t sentTotal() const { return sent[0] + sent[1] + sent[2]; }
};

struct PlayReport {
  std::vector<StreamReport> streams;
  double played_s = 0.0;  ///< playback time of the last message played [s]
  double wall_s = 0.0;    ///< from playback time 0 to the end, monotonic clock [s]
  Lateness lateness;      ///< of the messages released
  bool interrupted = false;
  std::size_t failed() const;
};

class StreamPlayer {
 public:
  /// Throws InputError for settings out of range and faults that name no stream played.
  StreamPlayer(std::vector<PlayedStream> streams, PlaySettings play, FaultSettings faults);
  ~StreamPlayer();
  StreamPlayer(const StreamPlayer&) = delete;
  StreamPlayer& operator=(const StreamPlayer&) = delete;

  /// Plays (once) until every stream has ended or `stop` becomes true. Throws InputError, before anything is sent, for
  /// an empty stream or unaligned streams that start too far apart.
  PlayReport play(const std::atomic<bool>& stop);

 private:
  struct Lane;
  void prime();
  void skipToOrigin(Lane& lane);
  Lane* earliest();
  void advance(Lane& lane);
  void deliver(Lane& lane);
  bool step(Lane& lane, const std::atomic<bool>& stop, PlayReport& report);

  std::vector<std::unique_ptr<Lane>> lanes_;
  PlaySettings play_;
  Pacer pacer_;
};

}  // namespace rivermap::replay
