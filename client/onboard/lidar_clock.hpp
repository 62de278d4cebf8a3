#pragma once
// The time of a live Velodyne's packets. A sensor locked to the GNSS receiver's PPS (its position packets say
// so) counts UTC microseconds past the hour: the hour comes from the $GPRMC it echoes (a replayed recording's
// day, not the host's), else from the host clock. Without PPS the sensor's clock runs free and is anchored to
// the host's at the first packet. Either way the offset of the sensor's time from the host's is measured on
// every packet; a change of it that lasts (10 packets beyond 0.2 s) is a clock jump: counted, reported, and
// taken out, so that the sweeps keep the timeline the GNSS epochs are on.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::onboard {

struct LidarClockSettings {
  double jump_s = 0.2;              ///< an offset change beyond this ...
  std::size_t jump_packets = 10;    ///< ... for this many packets in a row is a jump
  double offset_smoothing = 0.01;   ///< weight of a packet in the running offset
};

class LidarClock {
 public:
  explicit LidarClock(const LidarClockSettings& settings = {}) : settings_(settings) {}

  /// A position packet: PPS state and the echoed $GPRMC (whose date and time give the hour).
  void position(const velodyne::PositionPacket& packet, double received_utc_s);
  /// The UTC stamp of a data packet with `stamp_us` past the hour, received at `received_utc_s`.
  double stamp_s(std::uint32_t stamp_us, double received_utc_s);

  bool ppsLocked() const { return pps_locked_; }
  double offset_s() const { return offset_s_; }  ///< sensor time minus host time, smoothed
  std::size_t jumps() const { return jumps_; }

 private:
  double rawStamp_s(std::uint32_t stamp_us, double received_utc_s);
  void watchForJump(double raw_offset_s);

  LidarClockSettings settings_;
  bool pps_locked_ = false;
  std::optional<double> rmc_utc_s_;      ///< UTC of the last echoed $GPRMC, at the host time it came
  double rmc_received_utc_s_ = 0.0;
  std::optional<double> base_s_;         ///< UTC of microsecond 0 of the current hour, once anchored
  std::uint32_t last_us_ = 0;
  bool have_offset_ = false;
  double offset_s_ = 0.0, correction_s_ = 0.0;
  std::size_t off_run_ = 0, jumps_ = 0;
  double run_offset_s_ = 0.0;
};

}  // namespace rivermap::onboard
