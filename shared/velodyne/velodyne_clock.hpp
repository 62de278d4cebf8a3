#pragma once
// Velodyne packets carry microseconds past the top of the hour. With a GNSS receiver feeding the sensor PPS and
// NMEA ("PPS locked" in the position packets), that hour is a UTC hour, and only the hour itself is missing:
// take it from a reference time within +-30 minutes of the data (the position packets' $GPRMC, the GNSS log,
// or the capture time) by choosing the hour that puts the first packet nearest the reference. Without PPS the
// sensor's clock runs free from power-on; its microseconds then only give the time between packets, and the
// absolute time comes from the host that captured the first packet.
// Either way the hour counter is unwrapped as the microseconds roll over (captures longer than an hour).
#include <cstdint>
#include <optional>
#include <string_view>

namespace rivermap::velodyne {

enum class LidarClock {
  kAuto,  ///< kGnss if any position packet says PPS locked, else kHost
  kGnss,  ///< microseconds past the UTC hour (PPS-synchronised sensor)
  kHost,  ///< free-running sensor clock anchored at the first packet's capture time
};

std::optional<LidarClock> parseLidarClock(std::string_view text);  ///< "auto", "gnss", "host"
std::string_view toString(LidarClock clock);

/// The UTC stamp of `us_past_hour` in the hour that puts it nearest `reference_s` [s since the epoch].
double nearestHourStamp_s(std::uint32_t us_past_hour, double reference_s);

class VelodyneClock {
 public:
  /// kGnss: the hour from `reference_s`. kHost: anchored at the first packet's host stamp. kAuto is refused.
  VelodyneClock(LidarClock kind, double reference_s);

  /// The packet's stamp [UTC s]; `host_stamp_s` is the capture or receive time (used only by kHost, once).
  double stamp_s(std::uint32_t us_past_hour, double host_stamp_s);
  LidarClock kind() const { return kind_; }

 private:
  LidarClock kind_;
  double reference_s_;
  bool anchored_ = false;
  double base_s_ = 0.0;               ///< stamp of microsecond 0 of the current hour
  std::uint32_t last_us_ = 0;
};

}  // namespace rivermap::velodyne
