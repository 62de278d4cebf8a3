#pragma once
// What the recording tests share: packets they send, and the files they read back (through PcapReader, as
// rivermap-import does, and as raw NMEA text).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "client/recording/recorder.hpp"
#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/pcap_writer.hpp"

namespace rivermap::recording::test {

namespace fs = std::filesystem;

constexpr double kStart_s = 1712019600.0;  // 2024-04-02T01:00:00Z
constexpr std::size_t kDataBytes = 1206, kPositionBytes = 512;
constexpr std::uint64_t kDataRecordBytes = 58 + kDataBytes;  // pcap record and Ethernet/IPv4/UDP headers
constexpr std::uint64_t kPcapHeaderBytes = 24;

struct Datagram {
  double stamp_s = 0.0;
  std::uint16_t source_port = 0, destination_port = 0;
  std::uint32_t source_ip = 0;
  std::vector<std::uint8_t> payload;
};

/// Packet `i` of a test: a data packet, or every tenth a position packet, with bytes that tell them apart.
inline Datagram packet(int i, double stamp_s, bool with_position_packets = true) {
  const bool position = with_position_packets && i % 10 == 9;
  Datagram d;
  d.stamp_s = stamp_s;
  d.source_port = position ? 8308 : 2368;
  d.destination_port = position ? 8308 : 2368;
  d.source_ip = 0xC0A801C9;
  d.payload.resize(position ? kPositionBytes : kDataBytes);
  for (std::size_t k = 0; k < d.payload.size(); ++k) d.payload[k] = static_cast<std::uint8_t>(i * 7 + k * 13);
  return d;
}

inline void add(Recorder& recorder, const std::string& lidar, const Datagram& d) {
  velodyne::UdpEndpoints endpoints;
  endpoints.source_ip = d.source_ip;
  endpoints.source_port = d.source_port;
  endpoints.destination_port = d.destination_port;
  recorder.addLidarPacket(lidar, d.stamp_s, endpoints, d.payload.data(), d.payload.size());
}

inline std::vector<Datagram> readPcap(const fs::path& file) {
  velodyne::PcapReader reader(file);
  std::vector<Datagram> out;
  velodyne::UdpDatagram d;
  while (reader.next(d))
    out.push_back({d.capture_stamp_s, d.source_port, d.destination_port, d.source_ip,
                   std::vector<std::uint8_t>(d.payload, d.payload + d.size)});
  return out;
}

inline std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Names of the regular files in `folder`, sorted, the recorder's lock file left out.
inline std::vector<std::string> fileNames(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().filename() != ".recorder.lock")
      names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// Bytes of every file in `folder` (temporaries included), the lock file left out.
inline std::uint64_t folderBytes(const fs::path& folder) {
  std::uint64_t bytes = 0;
  for (const std::string& name : fileNames(folder)) bytes += fs::file_size(folder / name);
  return bytes;
}

/// Expects the datagrams read back to be those sent: count, stamps within 1 us, ports, address and bytes.
inline void expectSameDatagrams(const std::vector<Datagram>& read, const std::vector<Datagram>& sent) {
  ASSERT_EQ(read.size(), sent.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_NEAR(read[i].stamp_s, sent[i].stamp_s, 1e-6) << i;
    EXPECT_EQ(read[i].source_port, sent[i].source_port) << i;
    EXPECT_EQ(read[i].destination_port, sent[i].destination_port) << i;
    EXPECT_EQ(read[i].source_ip, sent[i].source_ip) << i;
    EXPECT_EQ(read[i].payload, sent[i].payload) << i;
  }
}

inline StreamStats streamNamed(const RecorderStats& stats, const std::string& name) {
  for (const StreamStats& stream : stats.streams)
    if (stream.name == name) return stream;
  throw std::runtime_error("no stream " + name);
}

}  // namespace rivermap::recording::test
