#pragma once
// Recording in service (client/recording) fed by the live sensors' threads: every LiDAR datagram as received,
// and the GNSS epochs as NMEA (GGA, RMC, GST: what rivermap-import reads), so any trip can become a survey
// pass. The recorder is not thread-safe; this guards it for the receiving threads.
#include <memory>
#include <mutex>

#include "client/onboard/live_sensor_source.hpp"
#include "client/recording/recorder.hpp"

namespace rivermap::onboard {

class ServiceRecording {
 public:
  /// Throws InputError naming the folder or a setting (as the Recorder does).
  explicit ServiceRecording(const recording::RecorderSettings& settings);
  /// Taps to put into LiveSettings; they refer to this object, which must outlive the source.
  PacketTap packetTap();
  EpochTap epochTap();
  void close();
  recording::RecorderStats stats() const;

 private:
  mutable std::mutex mutex_;
  recording::Recorder recorder_;
};

}  // namespace rivermap::onboard
