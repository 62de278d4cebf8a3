#pragma once
// UDP datagrams from a capture file, through libpcap (pcap and pcapng, micro- or nanosecond stamps). Link
// layers: Ethernet (with 802.1Q / 802.1ad tags), Linux cooked (SLL), BSD loopback and raw IPv4. Everything that
// is not an unfragmented IPv4/UDP datagram is counted and skipped; a record cut short by the capture's snap
// length is counted and skipped; a file cut short ends the reading with file_truncated set, never a crash.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

struct pcap;

namespace rivermap::velodyne {

struct UdpDatagram {
  double capture_stamp_s = 0.0;  ///< record time: the capturing host's clock, UTC seconds since the epoch
  std::uint32_t source_ip = 0, destination_ip = 0;  ///< host byte order
  std::uint16_t source_port = 0, destination_port = 0;
  const std::uint8_t* payload = nullptr;  ///< valid until the next call of next()
  std::size_t size = 0;
};

struct PcapStats {
  std::size_t records = 0;            ///< records read
  std::size_t udp = 0;                ///< IPv4/UDP datagrams returned
  std::size_t not_udp = 0;            ///< ARP, IPv6, TCP, ICMP, ...
  std::size_t fragments = 0;          ///< IPv4 fragments (Velodyne datagrams are never fragmented)
  std::size_t truncated_records = 0;  ///< shorter than their own headers say (snap length)
  bool file_truncated = false;        ///< the file ended inside a record; what came before was read
  std::string file_error;             ///< libpcap's message when reading stopped early
};

class PcapReader {
 public:
  /// Throws InputError naming the file when it cannot be opened, is no capture, or has a link type we cannot read.
  explicit PcapReader(const std::filesystem::path& path);
  ~PcapReader();
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;

  /// The next IPv4/UDP datagram; false at the end of the file or where a damaged file stops (see stats()).
  bool next(UdpDatagram& out);
  /// Byte offset of the next record, and a jump to one (classic pcap files only, e.g. an index of a capture
  /// written by PcapWriter); seek() throws InputError naming the file when the offset is past its end.
  std::uint64_t tell() const;
  void seek(std::uint64_t offset);
  const PcapStats& stats() const { return stats_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  bool parseRecord(const std::uint8_t* data, std::size_t captured, std::size_t original, UdpDatagram& out);

  std::filesystem::path path_;
  pcap* handle_ = nullptr;
  int link_type_ = 0;
  double stamp_scale_s_ = 1e-9;  ///< units of the record stamp's fraction
  PcapStats stats_;
};

}  // namespace rivermap::velodyne
