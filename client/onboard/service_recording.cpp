#include "client/onboard/service_recording.hpp"

#include "shared/nmea/nmea_writer.hpp"

namespace rivermap::onboard {

ServiceRecording::ServiceRecording(const recording::RecorderSettings& settings) : recorder_(settings) {}

PacketTap ServiceRecording::packetTap() {
  return [this](const std::string& lidar, double received_utc_s, std::uint16_t port, const std::uint8_t* data, std::size_t size) {
    velodyne::UdpEndpoints endpoints;
    endpoints.source_port = endpoints.destination_port = port;
    std::lock_guard<std::mutex> lock(mutex_);
    recorder_.addLidarPacket(lidar, received_utc_s, endpoints, data, size);
  };
}

EpochTap ServiceRecording::epochTap() {
  return [this](const nmea::GnssFix& fix) {
    const double at_s = fix.stamp_s;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& line : {nmea::formatGga(fix), nmea::formatRmc(fix), nmea::formatGst(fix)})
      recorder_.addNmea("gnss", at_s, line + "\r\n");
  };
}

void ServiceRecording::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  recorder_.close();
}

recording::RecorderStats ServiceRecording::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorder_.stats();
}

}  // namespace rivermap::onboard
