#include "shared/velodyne/pcap_reader.hpp"

#include <pcap/pcap.h>

#include <cstdio>
#include <string>

#include "shared/core/input_error.hpp"

namespace rivermap::velodyne {
namespace {

constexpr std::size_t kEthernetHeader = 14, kVlanTag = 4, kSllHeader = 16, kLoopbackHeader = 4;
constexpr std::size_t kUdpHeader = 8;
constexpr std::uint16_t kEtherIpv4 = 0x0800, kEtherVlan = 0x8100, kEtherQinQ = 0x88a8;
constexpr std::uint8_t kProtocolUdp = 17;
constexpr std::uint32_t kLoopbackInet = 2;  // AF_INET in BSD loopback headers (either byte order)

std::uint16_t be16(const std::uint8_t* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | p[3];
}

// Offset of the IPv4 header in a record, or npos when the link layer carries something else.
constexpr std::size_t kNotIpv4 = static_cast<std::size_t>(-1);

std::size_t ipv4Offset(int link_type, const std::uint8_t* data, std::size_t size) {
  switch (link_type) {
    case DLT_EN10MB: {
      std::size_t offset = 12;
      while (offset + 2 <= size) {
        const std::uint16_t type = be16(data + offset);
        if (type == kEtherVlan || type == kEtherQinQ) {
          offset += kVlanTag;
          continue;
        }
        return type == kEtherIpv4 ? offset + 2 : kNotIpv4;
      }
      return size < kEthernetHeader ? 0 : kNotIpv4;  // 0: let the length check count it as truncated
    }
    case DLT_LINUX_SLL:
      if (size < kSllHeader) return 0;
      return be16(data + 14) == kEtherIpv4 ? kSllHeader : kNotIpv4;
    case DLT_NULL:
    case DLT_LOOP: {
      if (size < kLoopbackHeader) return 0;
      const std::uint32_t family = be32(data);
      return family == kLoopbackInet || family == (kLoopbackInet << 24) ? kLoopbackHeader : kNotIpv4;
    }
    case DLT_RAW:
#ifdef DLT_IPV4
    case DLT_IPV4:
#endif
      return 0;
    default: return kNotIpv4;
  }
}

bool readableLinkType(int link_type) {
  switch (link_type) {
    case DLT_EN10MB:
    case DLT_LINUX_SLL:
    case DLT_NULL:
    case DLT_LOOP:
    case DLT_RAW:
#ifdef DLT_IPV4
    case DLT_IPV4:
#endif
      return true;
    default: return false;
  }
}

}  // namespace

std::uint64_t PcapReader::tell() const {
  const long at = std::ftell(pcap_file(handle_));
  return at < 0 ? 0 : static_cast<std::uint64_t>(at);
}

void PcapReader::seek(std::uint64_t offset) {
  std::FILE* file = pcap_file(handle_);
  if (std::fseek(file, 0, SEEK_END) != 0 || static_cast<std::uint64_t>(std::ftell(file)) < offset ||
      std::fseek(file, static_cast<long>(offset), SEEK_SET) != 0)
    throw InputError(path_.string() + ": no record at byte " + std::to_string(offset));
  stats_.file_truncated = false;
}

PcapReader::PcapReader(const std::filesystem::path& path) : path_(path) {
  char error[PCAP_ERRBUF_SIZE] = {};
  handle_ = pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, error);
  if (handle_ == nullptr) throw InputError(path.string() + ": cannot read as a pcap capture: " + error);
  link_type_ = pcap_datalink(handle_);
  if (pcap_get_tstamp_precision(handle_) != PCAP_TSTAMP_PRECISION_NANO) stamp_scale_s_ = 1e-6;
  if (!readableLinkType(link_type_)) {
    const char* name = pcap_datalink_val_to_name(link_type_);
    pcap_close(handle_);
    handle_ = nullptr;
    throw InputError(path.string() + ": link type " + std::to_string(link_type_) + " (" + (name ? name : "?") +
                     ") is not Ethernet, Linux cooked, loopback or raw IPv4");
  }
}

PcapReader::~PcapReader() {
  if (handle_ != nullptr) pcap_close(handle_);
}

bool PcapReader::next(UdpDatagram& out) {
  while (handle_ != nullptr) {
    pcap_pkthdr* header = nullptr;
    const u_char* data = nullptr;
    const int result = pcap_next_ex(handle_, &header, &data);
    if (result == PCAP_ERROR_BREAK) return false;  // end of file
    if (result != 1) {
      // libpcap reports a file that ends inside a record as an error; what came before stays valid.
      stats_.file_truncated = true;
      stats_.file_error = pcap_geterr(handle_);
      pcap_close(handle_);
      handle_ = nullptr;
      return false;
    }
    ++stats_.records;
    out.capture_stamp_s = static_cast<double>(header->ts.tv_sec) + static_cast<double>(header->ts.tv_usec) * stamp_scale_s_;
    if (parseRecord(data, header->caplen, header->len, out)) {
      ++stats_.udp;
      return true;
    }
  }
  return false;
}

bool PcapReader::parseRecord(const std::uint8_t* data, std::size_t captured, std::size_t original, UdpDatagram& out) {
  const std::size_t ip = ipv4Offset(link_type_, data, captured);
  if (ip == kNotIpv4) {
    ++stats_.not_udp;
    return false;
  }
  if (captured < ip + 20) {
    ++(captured < original ? stats_.truncated_records : stats_.not_udp);
    return false;
  }
  const std::uint8_t* header = data + ip;
  const std::size_t ihl = static_cast<std::size_t>(header[0] & 0x0F) * 4;
  if ((header[0] >> 4) != 4 || ihl < 20 || header[9] != kProtocolUdp) {
    ++stats_.not_udp;
    return false;
  }
  if ((be16(header + 6) & 0x3FFF) != 0) {  // more-fragments flag or a fragment offset
    ++stats_.fragments;
    return false;
  }
  const std::uint8_t* udp = header + ihl;
  if (captured < ip + ihl + kUdpHeader) {
    ++stats_.truncated_records;
    return false;
  }
  const std::size_t udp_length = be16(udp + 4);
  if (udp_length < kUdpHeader || ip + ihl + udp_length > captured) {
    ++stats_.truncated_records;  // the datagram says it is longer than what was captured
    return false;
  }
  out.source_ip = be32(header + 12);
  out.destination_ip = be32(header + 16);
  out.source_port = be16(udp);
  out.destination_port = be16(udp + 2);
  out.payload = udp + kUdpHeader;
  out.size = udp_length - kUdpHeader;
  return true;
}

}  // namespace rivermap::velodyne
