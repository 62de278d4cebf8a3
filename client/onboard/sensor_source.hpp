#pragma once
// Where the onboard runtime's sensor events come from: one interface, two sources (recorded_pass_source,
// live_sensor_source), so that the replay of a recording and a boat on the water run the same code.
#include <cstddef>
#include <string>
#include <vector>

#include "client/onboard/sensor_events.hpp"

namespace rivermap::onboard {

/// The state of one LiDAR's stream, for faults and the status topic. Host times on the monotonic clock.
struct LidarHealth {
  std::string lidar;
  double last_sweep_host_s = -1.0;   ///< negative: none yet
  std::size_t sweeps = 0, sweeps_dropped = 0;  ///< dropped: the runtime fell behind, the oldest went
  std::size_t sweeps_torn = 0;       ///< refused: times jumped inside it, or it did not follow the last
  std::size_t packets = 0, packets_lost = 0, packets_reordered = 0;
  double recent_loss_ratio = 0.0;    ///< of the data packets over about the last minute
  bool pps_locked = false;           ///< the sensor's clock is UTC (position packets say PPS locked)
  double clock_offset_s = 0.0;       ///< sensor clock minus host clock (UTC), the last one measured
  std::size_t clock_jumps = 0;
  double last_clock_jump_host_s = -1.0;
};

struct GnssHealth {
  double last_epoch_host_s = -1.0;
  std::size_t epochs = 0;
  std::string source;  ///< "gpsd host:port", "serial /dev/ttyUSB0", "log <file>"
};

struct SensorHealth {
  std::vector<LidarHealth> lidars;
  GnssHealth gnss;
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;
  /// The next event, waiting up to `timeout_s`; false when none came in that time (see finished()).
  virtual bool next(SensorEvent& event, double timeout_s) = 0;
  /// A recording that has played to its end; live sensors never finish.
  virtual bool finished() const = 0;
  virtual SensorHealth health() const = 0;
};

}  // namespace rivermap::onboard
