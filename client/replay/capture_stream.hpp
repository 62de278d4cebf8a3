#pragma once
// A Velodyne capture (pcap / pcapng) as a stream of the packets the sensor sent, stamped with their record
// times: data packets (1206 bytes) and position packets (512 bytes), on the sensor's ports in the file or, when
// those are not known, told apart by size. Other traffic is counted and skipped. Each packet is copied into one
// buffer the stream keeps (so faults may rewrite it): no allocation per packet once the buffer has grown.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "client/replay/timed_message.hpp"
#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/velodyne_pcap_source.hpp"

namespace rivermap::replay {

/// A record's byte offset in a classic pcap and a time at or before which it was captured (frames.csv of a
/// capture pass: the sweep's first firing and the record that holds it).
struct CaptureSeekPoint {
  double stamp_s = 0.0;
  std::uint64_t offset = 0;
};

struct CaptureStreamSettings {
  std::filesystem::path file;
  velodyne::VelodynePorts file_ports{0, 0};  ///< the sensor's UDP ports in the file; 0 = any (told by size)
  velodyne::VelodynePorts send_ports;        ///< destination ports given to the played packets
  std::vector<CaptureSeekPoint> index;       ///< by increasing stamp, for seekBefore(); may be empty
};

struct CaptureStreamStats {
  std::size_t data = 0, position = 0;  ///< packets read
  std::size_t skipped = 0;             ///< UDP datagrams that are no packet of this sensor
};

class CaptureStream : public MessageStream {
 public:
  /// Seconds an index point is taken before the wanted time: more than a packet takes to be captured.
  static constexpr double kSeekMargin_s = 0.01;

  /// Throws InputError naming the file when it cannot be opened or is no capture (as PcapReader).
  explicit CaptureStream(CaptureStreamSettings settings);

  bool next(TimedMessage& out) override;
  void seekBefore(double stamp_s) override;

  const CaptureStreamStats& stats() const { return stats_; }
  const velodyne::PcapStats& pcapStats() const { return reader_.stats(); }
  const CaptureStreamSettings& settings() const { return settings_; }

 private:
  bool classify(const velodyne::UdpDatagram& datagram, MessageKind& kind) const;

  CaptureStreamSettings settings_;
  velodyne::PcapReader reader_;
  std::vector<std::uint8_t> buffer_;
  CaptureStreamStats stats_;
};

}  // namespace rivermap::replay
