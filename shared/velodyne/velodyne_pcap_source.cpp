#include "shared/velodyne/velodyne_pcap_source.hpp"

namespace rivermap::velodyne {

bool classifyDatagram(std::uint16_t destination_port, std::size_t size, const VelodynePorts& ports, PacketKind& kind,
                      SourceStats& stats) {
  if (destination_port == ports.data) {
    if (size != kDataPacketSize) return ++stats.wrong_size, false;
    kind = PacketKind::kData;
    ++stats.data_packets;
    return true;
  }
  if (destination_port == ports.position) {
    if (size != kPositionPacketSize) return ++stats.wrong_size, false;
    kind = PacketKind::kPosition;
    ++stats.position_packets;
    return true;
  }
  ++stats.other_traffic;
  return false;
}

VelodynePcapSource::VelodynePcapSource(const std::filesystem::path& path, VelodynePorts ports)
    : reader_(path), ports_(ports) {}

bool VelodynePcapSource::next(VelodynePacket& out) {
  UdpDatagram datagram;
  while (reader_.next(datagram)) {
    if (!classifyDatagram(datagram.destination_port, datagram.size, ports_, out.kind, stats_)) continue;
    out.host_stamp_s = datagram.capture_stamp_s;
    out.data = datagram.payload;
    out.size = datagram.size;
    return true;
  }
  return false;
}

}  // namespace rivermap::velodyne
