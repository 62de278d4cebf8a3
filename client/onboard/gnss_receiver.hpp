#pragma once
// The boat's live GNSS: gpsd (client/sensors/gpsd_client) or a serial NMEA device (nmea_device), as epochs.
// Both group sentences into an epoch by their time and so complete it only when the next one starts, 0.2 s
// later at 5 Hz; the receiver completes it as soon as the device has been quiet for `epoch_quiet_s` after the
// epoch's last sentence (or gpsd report) instead.
#include <memory>
#include <string>
#include <vector>

#include "client/onboard/sensor_events.hpp"
#include "client/sensors/gpsd_client.hpp"
#include "client/sensors/nmea_device.hpp"

namespace rivermap::onboard {

struct LiveGnssSettings {
  enum class Kind { kNone, kGpsd, kSerial } kind = Kind::kGpsd;
  sensors::GpsdSettings gpsd;
  sensors::NmeaDeviceSettings serial;
  double epoch_quiet_s = 0.05;  ///< an epoch is complete this long after its last sentence
};

class GnssReceiver {
 public:
  explicit GnssReceiver(const LiveGnssSettings& settings, sensors::LinkEventHandler on_event = {});
  /// Reads for up to `timeout_s` and appends the epochs completed.
  void poll(double timeout_s, std::vector<GnssEpoch>& out);
  std::string name() const;

 private:
  LiveGnssSettings settings_;
  std::unique_ptr<sensors::GpsdClient> gpsd_;
  std::unique_ptr<sensors::NmeaDeviceReader> serial_;
  double lastInput_s() const;  ///< monotonic host time of the device's last input

  std::vector<nmea::GnssFix> fixes_;
  double completed_input_s_ = -1e300;  ///< the last input when the epoch in progress was last completed
};

}  // namespace rivermap::onboard
