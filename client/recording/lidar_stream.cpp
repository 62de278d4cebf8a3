#include "client/recording/lidar_stream.hpp"

#include <exception>

namespace rivermap::recording {

LidarStream::LidarStream(std::string name, const RecorderSettings& settings, FolderBudget& budget)
    : StreamRecorder(StreamKind::kLidar, std::move(name), settings, budget) {}

LidarStream::~LidarStream() = default;  // an uncommitted writer removes its temporary file

void LidarStream::add(double host_stamp_s, const velodyne::UdpEndpoints& endpoints, const std::uint8_t* data,
                      std::size_t size) noexcept {
  if (size > kMaxPayloadBytes || (size > 0 && data == nullptr)) {
    reject("datagram larger than 65507 bytes, or without data");
    return;
  }
  const std::uint64_t record_bytes = kRecordOverheadBytes + size;
  if (!beginRecord(host_stamp_s, record_bytes)) return;
  try {
    writer_->write(host_stamp_s, endpoints, data, size);
  } catch (const std::exception& error) {
    fail(error.what(), true);
    return;
  }
  endRecord(record_bytes);
}

void LidarStream::openWriter(const std::filesystem::path& path) {
  writer_ = std::make_unique<velodyne::PcapWriter>(path);
}

void LidarStream::commitWriter() {
  writer_->commit();
  writer_.reset();
}

}  // namespace rivermap::recording
