#pragma once
// Velodyne packets from a capture file (and, in client/sensors, from the live sensor), sorted by UDP destination port and size: data
// packets (1206 bytes, port 2368) and position packets (512 bytes, port 8308). Other traffic and datagrams of
// the wrong size on those ports are counted and skipped.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::velodyne {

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
  /// Byte offset of the next record, and a jump to one (PcapReader::tell, seek).
  std::uint64_t tell() const { return reader_.tell(); }
  void seek(std::uint64_t offset) { reader_.seek(offset); }
  const SourceStats& stats() const { return stats_; }
  const PcapStats& pcapStats() const { return reader_.stats(); }

 private:
  PcapReader reader_;
  VelodynePorts ports_;
  SourceStats stats_;
};

}  // namespace rivermap::velodyne
