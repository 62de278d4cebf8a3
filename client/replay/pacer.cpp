#include "client/replay/pacer.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>

namespace rivermap::replay {
namespace {

timespec toTimespec(double t_s) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(std::floor(t_s));
  ts.tv_nsec = static_cast<long>((t_s - static_cast<double>(ts.tv_sec)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) ts.tv_sec += 1, ts.tv_nsec -= 1000000000L;
  return ts;
}

}  // namespace

double monotonicNow_s() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void Pacer::start(double delay_s) {
  start_s_ = monotonicNow_s() + std::max(0.0, delay_s);
  lateness_ = {};
}

double Pacer::elapsed_s() const { return monotonicNow_s() - start_s_; }

bool Pacer::waitFor(double playback_s, const std::atomic<bool>& stop) {
  const double deadline_s = start_s_ + std::max(0.0, playback_s) / rate_;
  for (double now_s = monotonicNow_s(); now_s < deadline_s; now_s = monotonicNow_s()) {
    if (stop.load()) return false;
    const timespec until = toTimespec(std::min(deadline_s, now_s + kSlice_s));
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &until, nullptr);  // EINTR: the loop looks at `stop`
  }
  if (stop.load()) return false;
  const double late_s = monotonicNow_s() - deadline_s;
  ++lateness_.messages;
  lateness_.sum_s += late_s;
  lateness_.max_s = std::max(lateness_.max_s, late_s);
  return true;
}

}  // namespace rivermap::replay
