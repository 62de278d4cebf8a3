#pragma once
// Live Velodyne packets from non-blocking UDP sockets, sorted by destination port and size as a capture file's
// are (shared/velodyne/velodyne_pcap_source).
#include <cstdint>
#include <string>
#include <vector>

#include "shared/velodyne/velodyne_pcap_source.hpp"

namespace rivermap::sensors {

using velodyne::PacketKind;
using velodyne::SourceStats;
using velodyne::VelodynePacket;
using velodyne::VelodynePorts;

struct UdpSourceSettings {
  std::string bind_address = "0.0.0.0";  ///< the sensor sends to broadcast or to this host
  VelodynePorts ports;                   ///< 0 binds an ephemeral port (tests), see dataPort()
  int receive_buffer_bytes = 8 << 20;    ///< a VLP-32C in dual mode sends ~3.6 MB/s; a stalled reader must not drop
};

/// Live packets from non-blocking UDP sockets with a timeout. Throws std::runtime_error naming the address and
/// port when a socket cannot be bound.
class VelodyneUdpSource {
 public:
  explicit VelodyneUdpSource(const UdpSourceSettings& settings = {});
  ~VelodyneUdpSource();
  VelodyneUdpSource(const VelodyneUdpSource&) = delete;
  VelodyneUdpSource& operator=(const VelodyneUdpSource&) = delete;

  /// Waits up to `timeout_s` for a packet; false when none came.
  bool next(VelodynePacket& out, double timeout_s);
  std::uint16_t dataPort() const { return data_port_; }
  std::uint16_t positionPort() const { return position_port_; }
  const SourceStats& stats() const { return stats_; }

 private:
  bool receiveFrom(int fd, VelodynePacket& out);

  int data_fd_ = -1, position_fd_ = -1;
  std::uint16_t data_port_ = 0, position_port_ = 0;
  VelodynePorts ports_;
  std::vector<std::uint8_t> buffer_;
  SourceStats stats_;
};

}  // namespace rivermap::sensors
