#pragma once
// Messages as UDP datagrams to one host: to the message's own port (LiDAR packets) or to a fixed one (NMEA
// lines for a receiver on the network). Broadcast addresses are allowed, as a Velodyne sends to 255.255.255.255.
#include <cstdint>
#include <string>

#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

struct UdpSinkSettings {
  std::string host = "127.0.0.1";   ///< IPv4 address or host name
  std::uint16_t port = 0;           ///< 0: each message's own port
  int send_buffer_bytes = 1 << 20;  ///< room for a burst of packets released together after a late wake-up
  std::string label;                ///< what describe() says; "" = "udp HOST[:PORT]"
};

class UdpSink : public MessageSink {
 public:
  /// Throws InputError naming the host when it does not resolve to an IPv4 address; std::runtime_error when
  /// the socket cannot be made.
  explicit UdpSink(const UdpSinkSettings& settings);
  ~UdpSink() override;
  UdpSink(const UdpSink&) = delete;
  UdpSink& operator=(const UdpSink&) = delete;

  bool send(const TimedMessage& message) override;
  std::string describe() const override;
  /// errno text of the last failed send ("" when none failed).
  const std::string& lastError() const { return last_error_; }

 private:
  int fd_ = -1;
  std::uint32_t address_ = 0;  ///< network byte order
  UdpSinkSettings settings_;
  std::string last_error_;
};

}  // namespace rivermap::replay
