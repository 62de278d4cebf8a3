#pragma once
// Hand-built Velodyne packets and captures for the tests: data and position packets byte by byte as
// the manuals lay them out, and pcap files written through libpcap's own dump API.
#include <pcap/pcap.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rivermap::velodyne::fake {

using Bytes = std::vector<std::uint8_t>;

inline void put16(Bytes& b, size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put32(Bytes& b, size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

struct DataPacketSpec {
  std::uint16_t azimuth0 = 0;  ///< block 0 azimuth [0.01 deg]
  std::uint16_t step = 40;     ///< azimuth advance per firing (per block, per block pair in dual mode)
  std::uint32_t stamp_us = 0;
  std::uint8_t mode = 0x37;
  std::uint8_t product = 0x22;
  /// raw distance (units of the distance resolution) of block, channel
  std::function<std::uint16_t(int, int)> distance = [](int, int) { return std::uint16_t{5000}; };
  std::function<std::uint8_t(int, int)> reflectivity = [](int, int) { return std::uint8_t{100}; };
};

inline Bytes dataPacket(const DataPacketSpec& spec) {
  Bytes b(1206, 0);
  const bool dual = spec.mode == 0x39;
  for (int block = 0; block < 12; ++block) {
    const size_t at = static_cast<size_t>(block) * 100;
    const int firing = dual ? block / 2 : block;
    put16(b, at, 0xEEFF);
    put16(b, at + 2, static_cast<std::uint16_t>((spec.azimuth0 + firing * spec.step) % 36000));
    for (int c = 0; c < 32; ++c) {
      put16(b, at + 4 + 3 * static_cast<size_t>(c), spec.distance(block, c));
      b[at + 6 + 3 * static_cast<size_t>(c)] = spec.reflectivity(block, c);
    }
  }
  put32(b, 1200, spec.stamp_us);
  b[1204] = spec.mode;
  b[1205] = spec.product;
  return b;
}

inline Bytes positionPacket(std::uint32_t stamp_us, std::uint8_t pps, const std::string& nmea) {
  Bytes b(512, 0);
  put32(b, 198, stamp_us);
  b[202] = pps;
  for (size_t i = 0; i < nmea.size() && 206 + i < b.size(); ++i) b[206 + i] = static_cast<std::uint8_t>(nmea[i]);
  return b;
}

/// Ethernet + IPv4 + UDP around a payload, as a sensor at 192.168.1.201 sends it.
inline Bytes udpFrame(std::uint16_t destination_port, const Bytes& payload, std::uint16_t fragment_field = 0x4000) {
  Bytes f(14 + 20 + 8, 0);
  f[12] = 0x08;  // IPv4
  f[14] = 0x45;
  const size_t ip_length = 20 + 8 + payload.size();
  f[16] = static_cast<std::uint8_t>(ip_length >> 8);
  f[17] = static_cast<std::uint8_t>(ip_length & 0xFF);
  f[20] = static_cast<std::uint8_t>(fragment_field >> 8);
  f[21] = static_cast<std::uint8_t>(fragment_field & 0xFF);
  f[22] = 64;
  f[23] = 17;  // UDP
  const std::uint8_t source[4] = {192, 168, 1, 201}, destination[4] = {255, 255, 255, 255};
  for (int i = 0; i < 4; ++i) f[26 + static_cast<size_t>(i)] = source[i], f[30 + static_cast<size_t>(i)] = destination[i];
  const std::uint16_t udp_length = static_cast<std::uint16_t>(8 + payload.size());
  f[34] = 0x09, f[35] = 0x40;  // source port 2368
  f[36] = static_cast<std::uint8_t>(destination_port >> 8);
  f[37] = static_cast<std::uint8_t>(destination_port & 0xFF);
  f[38] = static_cast<std::uint8_t>(udp_length >> 8);
  f[39] = static_cast<std::uint8_t>(udp_length & 0xFF);
  f.insert(f.end(), payload.begin(), payload.end());
  return f;
}

/// A capture written with pcap_dump (Ethernet link type, microsecond stamps).
class PcapWriter {
 public:
  explicit PcapWriter(const std::filesystem::path& path) {
    dead_ = pcap_open_dead(DLT_EN10MB, 65535);
    dumper_ = pcap_dump_open(dead_, path.c_str());
    if (dumper_ == nullptr) throw std::runtime_error("cannot write " + path.string());
  }
  ~PcapWriter() { close(); }
  /// `captured` < frame size records a frame cut by the snap length.
  void frame(double stamp_s, const Bytes& frame, size_t captured = SIZE_MAX) {
    pcap_pkthdr header{};
    header.ts.tv_sec = static_cast<time_t>(stamp_s);
    header.ts.tv_usec = static_cast<suseconds_t>((stamp_s - static_cast<double>(header.ts.tv_sec)) * 1e6 + 0.5);
    header.len = static_cast<bpf_u_int32>(frame.size());
    header.caplen = static_cast<bpf_u_int32>(std::min(captured, frame.size()));
    pcap_dump(reinterpret_cast<u_char*>(dumper_), &header, frame.data());
  }
  void close() {
    if (dumper_ != nullptr) pcap_dump_close(dumper_);
    if (dead_ != nullptr) pcap_close(dead_);
    dumper_ = nullptr;
    dead_ = nullptr;
  }

 private:
  pcap_t* dead_ = nullptr;
  pcap_dumper_t* dumper_ = nullptr;
};

}  // namespace rivermap::velodyne::fake
