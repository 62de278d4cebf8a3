#include "shared/velodyne/velodyne_clock.hpp"

#include <cmath>
#include <stdexcept>

namespace rivermap::velodyne {
namespace {

constexpr double kHour_s = 3600.0;
constexpr std::uint32_t kHalfHour_us = 1800u * 1000000u;

}  // namespace

std::optional<LidarClock> parseLidarClock(std::string_view text) {
  if (text == "auto") return LidarClock::kAuto;
  if (text == "gnss") return LidarClock::kGnss;
  if (text == "host") return LidarClock::kHost;
  return std::nullopt;
}

std::string_view toString(LidarClock clock) {
  switch (clock) {
    case LidarClock::kAuto: return "auto";
    case LidarClock::kGnss: return "gnss";
    case LidarClock::kHost: return "host";
  }
  return "auto";
}

double nearestHourStamp_s(std::uint32_t us_past_hour, double reference_s) {
  const double past_hour_s = us_past_hour * 1e-6;
  const double hour_s = std::round((reference_s - past_hour_s) / kHour_s) * kHour_s;
  return hour_s + past_hour_s;
}

VelodyneClock::VelodyneClock(LidarClock kind, double reference_s) : kind_(kind), reference_s_(reference_s) {
  if (kind == LidarClock::kAuto) throw std::invalid_argument("VelodyneClock needs gnss or host, not auto");
}

double VelodyneClock::stamp_s(std::uint32_t us_past_hour, double host_stamp_s) {
  if (!anchored_) {
    anchored_ = true;
    last_us_ = us_past_hour;
    const double first_s = kind_ == LidarClock::kGnss ? nearestHourStamp_s(us_past_hour, reference_s_) : host_stamp_s;
    base_s_ = first_s - us_past_hour * 1e-6;
  }
  // A jump of more than half an hour is the counter rolling over (or a late packet from before a rollover).
  if (last_us_ > us_past_hour && last_us_ - us_past_hour > kHalfHour_us) base_s_ += kHour_s;
  if (us_past_hour > last_us_ && us_past_hour - last_us_ > kHalfHour_us) base_s_ -= kHour_s;
  last_us_ = us_past_hour;
  return base_s_ + us_past_hour * 1e-6;
}

}  // namespace rivermap::velodyne
