#pragma once
// A LiDAR's datagrams (data and position packets alike) as pcap files, through velodyne::PcapWriter: each with
// its own UDP endpoints and the host clock's receive stamp as the capture stamp, as rivermap-import reads them.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "client/recording/stream_recorder.hpp"
#include "shared/velodyne/pcap_writer.hpp"

namespace rivermap::recording {

class LidarStream final : public StreamRecorder {
 public:
  LidarStream(std::string name, const RecorderSettings& settings, FolderBudget& budget);
  ~LidarStream() override;

  /// One datagram received at `host_stamp_s` [UTC s]; never throws (see StreamRecorder).
  void add(double host_stamp_s, const velodyne::UdpEndpoints& endpoints, const std::uint8_t* data,
           std::size_t size) noexcept;

  static constexpr std::uint64_t kFileHeaderBytes = 24;      ///< pcap global header
  static constexpr std::uint64_t kRecordOverheadBytes = 58;  ///< record header, Ethernet, IPv4 and UDP headers
  static constexpr std::size_t kMaxPayloadBytes = 65507;     ///< the most an IPv4 UDP datagram carries

 private:
  void openWriter(const std::filesystem::path& path) override;
  void commitWriter() override;
  void dropWriter() noexcept override { writer_.reset(); }
  std::uint64_t headerBytes() const override { return kFileHeaderBytes; }

  std::unique_ptr<velodyne::PcapWriter> writer_;
};

}  // namespace rivermap::recording
