#include "client/replay/capture_stream.hpp"

#include <algorithm>
#include <cstring>

namespace rivermap::replay {

using velodyne::kDataPacketSize;
using velodyne::kPositionPacketSize;

CaptureStream::CaptureStream(CaptureStreamSettings settings) : settings_(std::move(settings)), reader_(settings_.file) {
  buffer_.reserve(kDataPacketSize);
}

bool CaptureStream::classify(const velodyne::UdpDatagram& datagram, MessageKind& kind) const {
  const auto& ports = settings_.file_ports;
  if (datagram.size == kDataPacketSize && (ports.data == 0 || datagram.destination_port == ports.data)) {
    kind = MessageKind::kLidarData;
    return true;
  }
  if (datagram.size == kPositionPacketSize && (ports.position == 0 || datagram.destination_port == ports.position)) {
    kind = MessageKind::kLidarPosition;
    return true;
  }
  return false;
}

bool CaptureStream::next(TimedMessage& out) {
  velodyne::UdpDatagram datagram;
  while (reader_.next(datagram)) {
    if (!classify(datagram, out.kind)) {
      ++stats_.skipped;
      continue;
    }
    ++(out.kind == MessageKind::kLidarData ? stats_.data : stats_.position);
    buffer_.resize(datagram.size);  // within the reserved capacity: no allocation
    std::memcpy(buffer_.data(), datagram.payload, datagram.size);
    out.stamp_s = datagram.capture_stamp_s;
    out.port = out.kind == MessageKind::kLidarData ? settings_.send_ports.data : settings_.send_ports.position;
    out.data = buffer_.data();
    out.size = datagram.size;
    return true;
  }
  return false;
}

void CaptureStream::seekBefore(double stamp_s) {
  const auto& index = settings_.index;
  const auto after = std::upper_bound(index.begin(), index.end(), stamp_s - kSeekMargin_s,
                                      [](double t, const CaptureSeekPoint& point) { return t < point.stamp_s; });
  if (after == index.begin()) return;
  const std::uint64_t offset = std::prev(after)->offset;
  if (offset > reader_.tell()) reader_.seek(offset);
}

}  // namespace rivermap::replay
