#pragma once
// Live inputs lose their device or daemon (a USB receiver unplugged, gpsd restarted). They report it and try
// again with exponential backoff, never throwing: the odometry must keep running on the LiDAR meanwhile.
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

namespace rivermap::sensors {

/// How a live input's link went; `last_error` says why the last attempt or connection failed.
struct LinkStats {
  std::size_t connects = 0;         ///< successful (re)connections
  std::size_t losses = 0;           ///< connections that broke
  std::size_t failed_attempts = 0;  ///< attempts that did not connect
  std::string last_error;
};

/// Called with a one-line message for each change ("gpsd 127.0.0.1:2947: lost (...), retry in 0.4 s").
using LinkEventHandler = std::function<void(const std::string& message)>;

struct RetrySettings {
  double initial_delay_s = 0.2;  ///< wait after the first failure
  double max_delay_s = 5.0;      ///< the wait doubles up to this
};

class Reconnector {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Reconnector(RetrySettings settings = {}) : settings_(settings), delay_s_(settings.initial_delay_s) {}

  bool due(Clock::time_point now = Clock::now()) const { return now >= next_attempt_; }
  /// Schedules the next attempt one delay from now and doubles the delay; returns the delay used [s].
  double failed(Clock::time_point now = Clock::now()) {
    const double used_s = delay_s_;
    next_attempt_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(used_s));
    delay_s_ = delay_s_ * 2.0 > settings_.max_delay_s ? settings_.max_delay_s : delay_s_ * 2.0;
    return used_s;
  }
  void connected() { delay_s_ = settings_.initial_delay_s; }

 private:
  RetrySettings settings_;
  double delay_s_;
  Clock::time_point next_attempt_{};
};

}  // namespace rivermap::sensors
