#include "client/onboard/lidar_clock.hpp"

#include <cmath>
#include <string>

#include "shared/nmea/nmea_log.hpp"
#include "shared/velodyne/velodyne_clock.hpp"

namespace rivermap::onboard {

namespace {
constexpr double kHour_s = 3600.0;
constexpr std::uint32_t kHalfHour_us = 1800000000u;
}  // namespace

void LidarClock::position(const velodyne::PositionPacket& packet, double received_utc_s) {
  pps_locked_ = packet.pps == velodyne::PpsStatus::kLocked;
  if (packet.nmea.empty()) return;
  nmea::NmeaParser parser;
  std::vector<nmea::GnssFix> fixes;
  parser.feed(packet.nmea, fixes);
  parser.finish(fixes);
  for (const auto& fix : fixes)
    if (std::isfinite(fix.stamp_s)) rmc_utc_s_ = fix.stamp_s, rmc_received_utc_s_ = received_utc_s;
}

double LidarClock::rawStamp_s(std::uint32_t stamp_us, double received_utc_s) {
  if (!base_s_) {
    // The hour: the echoed $GPRMC's, carried forward by the host clock since it came; else the host's.
    const double reference_s = pps_locked_ && rmc_utc_s_ ? *rmc_utc_s_ + (received_utc_s - rmc_received_utc_s_) : received_utc_s;
    const double first_s = pps_locked_ ? velodyne::nearestHourStamp_s(stamp_us, reference_s) : received_utc_s;
    base_s_ = first_s - stamp_us * 1e-6;
  } else if (last_us_ > stamp_us && last_us_ - stamp_us > kHalfHour_us) {
    *base_s_ += kHour_s;  // the microseconds rolled over into the next hour
  } else if (stamp_us > last_us_ && stamp_us - last_us_ > kHalfHour_us) {
    *base_s_ -= kHour_s;  // a late packet from before a rollover
  }
  last_us_ = stamp_us;
  return *base_s_ + stamp_us * 1e-6;
}

void LidarClock::watchForJump(double raw_offset_s) {
  if (!have_offset_) {
    offset_s_ = raw_offset_s, have_offset_ = true;
    return;
  }
  const double off_s = raw_offset_s - correction_s_ - offset_s_;
  if (std::abs(off_s) <= settings_.jump_s) {
    offset_s_ += settings_.offset_smoothing * off_s;
    off_run_ = 0;
    return;
  }
  // Beyond the jump threshold: a host that stalled delivers late once; a clock that jumped stays off.
  run_offset_s_ = off_run_ == 0 ? off_s : run_offset_s_;
  if (++off_run_ < settings_.jump_packets) return;
  correction_s_ += run_offset_s_;
  off_run_ = 0;
  ++jumps_;
}

double LidarClock::stamp_s(std::uint32_t stamp_us, double received_utc_s) {
  const double raw_s = rawStamp_s(stamp_us, received_utc_s);
  watchForJump(raw_s - received_utc_s);
  return raw_s - correction_s_;
}

}  // namespace rivermap::onboard
