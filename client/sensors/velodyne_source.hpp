#pragma once
// Velodyne packets from a capture file or from the live sensor, sorted by UDP destination port and size: data
// packets (1206 bytes, port 2368) and position packets (512 bytes, port 8308). Other traffic and datagrams of
// the wrong size on those ports are counted and skipped.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "client/sensors/pcap_reader.hpp"
#include "client/sensors/velodyne_packet.hpp"

namespace rivermap::sensors {

enum class PacketKind { kData, kPosition };

struct VelodynePacket {
  PacketKind kind = PacketKind::kData;
  double host_stamp_s = 0.0;  ///< capture record time, or receive time for live packets (host clock, UTC)
  const std::uint8_t* data = nullptr;  ///< valid until the next call of next()
  std::size_t size = 0;
};

struct VelodynePorts {
  std::uint16_t data = kDataPort;
  std::uint16_t position = kPositionPort;
};

struct SourceStats {
  std::size_t data_packets = 0, position_packets = 0;
  std::size_t wrong_size = 0;     ///< on a Velodyne port, but not 1206 / 512 bytes
  std::size_t other_traffic = 0;  ///< UDP to other ports
};

/// Port and size rules shared by both sources; false (and a count) for anything that is not a Velodyne packet.
bool classifyDatagram(std::uint16_t destination_port, std::size_t size, const VelodynePorts& ports, PacketKind& kind,
                      SourceStats& stats);

class VelodynePcapSource {
 public:
  /// Throws InputError as PcapReader does.
  explicit VelodynePcapSource(const std::filesystem::path& path, VelodynePorts ports = {});
  /// The next Velodyne packet; false at the end (a truncated file ends early: pcapStats().file_truncated).
  bool next(VelodynePacket& out);
  const SourceStats& stats() const { return stats_; }
  const PcapStats& pcapStats() const { return reader_.stats(); }

 private:
  PcapReader reader_;
  VelodynePorts ports_;
  SourceStats stats_;
};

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
