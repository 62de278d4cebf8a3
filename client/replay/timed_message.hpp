#pragma once
// What a replay plays: timed messages (a LiDAR's UDP packets, a GNSS receiver's NMEA lines) from streams that
// give them in time order, handed to sinks (a UDP socket, a pseudo-terminal) when their time has come.
#include <cstddef>
#include <cstdint>
#include <string>

namespace rivermap::replay {

enum class MessageKind { kLidarData, kLidarPosition, kNmeaLine };
constexpr std::size_t kMessageKinds = 3;
inline std::size_t indexOf(MessageKind kind) { return static_cast<std::size_t>(kind); }

struct TimedMessage {
  double stamp_s = 0.0;  ///< when it was recorded [s]: the pcap record stamp, the NMEA line's epoch (UTC)
  MessageKind kind = MessageKind::kLidarData;
  std::uint16_t port = 0;        ///< UDP destination port of a LiDAR packet; 0 for NMEA lines
  std::uint8_t* data = nullptr;  ///< owned by the stream, valid (and writable) until its next next()
  std::size_t size = 0;
};

/// A recorded stream, in time order.
class MessageStream {
 public:
  virtual ~MessageStream() = default;
  /// The next message; false at the end.
  virtual bool next(TimedMessage& out) = 0;
  /// Moves forward to a point at or before the first message stamped `stamp_s` or later, so that a replay
  /// starting there need not read everything before it. Never moves back; a stream that cannot jump stays.
  virtual void seekBefore(double stamp_s) { (void)stamp_s; }
};

/// Where messages go. send() returns false when the message could not be delivered (counted, not fatal).
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual bool send(const TimedMessage& message) = 0;
  virtual std::string describe() const = 0;  ///< "udp 127.0.0.1", "pty /tmp/gps0 -> /dev/pts/4"
};

}  // namespace rivermap::replay
