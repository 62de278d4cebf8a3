#pragma once
// UDP datagrams into a classic pcap file (Ethernet link type, microsecond stamps), the format Wireshark,
// VeloView, tcpreplay and PcapReader read. The file is written under a temporary name and appears whole on
// commit(); a writer destroyed without commit() leaves nothing. offset() is the byte position where the next
// record starts, for indexing a capture.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <vector>

namespace rivermap::velodyne {

struct UdpEndpoints {
  std::uint32_t source_ip = 0xC0A801C9;       ///< 192.168.1.201, a Velodyne's factory address (host byte order)
  std::uint32_t destination_ip = 0xFFFFFFFF;  ///< broadcast, as the sensor sends by default
  std::uint16_t source_port = 2368, destination_port = 2368;
};

class PcapWriter {
 public:
  /// Throws std::runtime_error naming the file when it cannot be created.
  explicit PcapWriter(std::filesystem::path path);
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;

  /// One datagram captured at `stamp_s` [UTC s]; throws std::runtime_error on a write failure.
  void write(double stamp_s, const UdpEndpoints& endpoints, const std::uint8_t* payload, std::size_t size);
  std::uint64_t offset() const { return offset_; }
  std::uint64_t records() const { return records_; }
  /// Flushes, closes and renames into place; throws std::runtime_error naming the file on failure.
  void commit();

 private:
  std::filesystem::path path_, temporary_;
  std::FILE* file_ = nullptr;
  std::uint64_t offset_ = 0, records_ = 0;
  std::uint16_t ip_id_ = 0;
  std::vector<std::uint8_t> record_;
};

}  // namespace rivermap::velodyne
