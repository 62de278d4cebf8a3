#pragma once
// What the boat's sensors deliver to the onboard runtime, whatever the source (a recorded pass replayed, or
// live sensors): complete LiDAR sweeps and GNSS epochs, in the order they became available.
#include <string>
#include <variant>

#include "shared/io/lidar_pcd.hpp"
#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::onboard {

struct LidarSweep {
  std::string lidar;        ///< the LiDAR's name in the boat's configuration (e.g. "vlp32c")
  double stamp_s = 0.0;     ///< UTC time of the sweep's first firing
  io::LidarCloud cloud;     ///< sensor frame at that firing, t from it
  double complete_host_s = 0.0;  ///< monotonic host time at which the sweep's last packet arrived
};

struct GnssEpoch {
  nmea::GnssFix fix;
  double received_host_s = 0.0;  ///< monotonic host time of arrival
};

using SensorEvent = std::variant<LidarSweep, GnssEpoch>;

}  // namespace rivermap::onboard
