#include "shared/velodyne/pcap_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace rivermap::velodyne {

namespace {

constexpr std::uint32_t kPcapMagic = 0xA1B2C3D4;  // microsecond stamps, written in host (little) endian
constexpr std::uint32_t kLinkEthernet = 1;
constexpr std::size_t kEthernetHeader = 14, kIpv4Header = 20, kUdpHeader = 8;

void le16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void le32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
void be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
void be32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

std::uint16_t ipChecksum(const std::uint8_t* header) {
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < kIpv4Header; i += 2) sum += static_cast<std::uint32_t>(header[i] << 8 | header[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  return static_cast<std::uint16_t>(~sum);
}

}  // namespace

PcapWriter::PcapWriter(std::filesystem::path path)
    : path_(std::move(path)), temporary_(path_.string() + ".tmp-" + std::to_string(::getpid())) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw std::runtime_error(path_.string() + ": cannot create (" + std::strerror(errno) + ")");
  std::vector<std::uint8_t> header(24, 0);
  le32(header, 0, kPcapMagic);
  le16(header, 4, 2);   // version 2.4
  le16(header, 6, 4);
  le32(header, 16, 65535);  // snap length
  le32(header, 20, kLinkEthernet);
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size())
    throw std::runtime_error(path_.string() + ": write failed");
  offset_ = header.size();
}

PcapWriter::~PcapWriter() {
  if (file_) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
  }
}

void PcapWriter::write(double stamp_s, const UdpEndpoints& e, const std::uint8_t* payload, std::size_t size) {
  const std::size_t frame = kEthernetHeader + kIpv4Header + kUdpHeader + size;
  std::vector<std::uint8_t>& record = record_;  // reused: no allocation per packet once grown
  record.assign(16 + frame, 0);
  const double whole = std::floor(stamp_s);
  std::uint32_t micros = static_cast<std::uint32_t>(std::llround((stamp_s - whole) * 1e6));
  std::uint32_t seconds = static_cast<std::uint32_t>(whole);
  if (micros >= 1000000u) micros -= 1000000u, ++seconds;
  le32(record, 0, seconds);
  le32(record, 4, micros);
  le32(record, 8, static_cast<std::uint32_t>(frame));
  le32(record, 12, static_cast<std::uint32_t>(frame));
  std::uint8_t* eth = record.data() + 16;
  std::memset(eth, 0xFF, 6);                                             // broadcast destination MAC
  const std::uint8_t source_mac[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};  // Velodyne's OUI
  std::memcpy(eth + 6, source_mac, 6);
  be16(eth + 12, 0x0800);
  std::uint8_t* ip = eth + kEthernetHeader;
  ip[0] = 0x45;
  be16(ip + 2, static_cast<std::uint16_t>(kIpv4Header + kUdpHeader + size));
  be16(ip + 4, ip_id_++);
  be16(ip + 6, 0x4000);  // don't fragment
  ip[8] = 64;
  ip[9] = 17;  // UDP
  be32(ip + 12, e.source_ip);
  be32(ip + 16, e.destination_ip);
  be16(ip + 10, ipChecksum(ip));
  std::uint8_t* udp = ip + kIpv4Header;
  be16(udp, e.source_port);
  be16(udp + 2, e.destination_port);
  be16(udp + 4, static_cast<std::uint16_t>(kUdpHeader + size));  // checksum 0: none (allowed for IPv4)
  std::memcpy(udp + kUdpHeader, payload, size);
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size())
    throw std::runtime_error(path_.string() + ": write failed (" + std::strerror(errno) + ")");
  offset_ += record.size();
  ++records_;
}

void PcapWriter::commit() {
  if (!file_) throw std::runtime_error(path_.string() + ": already committed");
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) throw std::runtime_error(path_.string() + ": write failed on close");
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error) throw std::runtime_error(path_.string() + ": cannot rename into place (" + error.message() + ")");
}

}  // namespace rivermap::velodyne
