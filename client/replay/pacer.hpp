#pragma once
// Real-time pacing against absolute deadlines on the monotonic clock: message i is due at start + t_i / rate,
// so sleeping late once never shifts the messages after it (no drift). Sleeps (clock_nanosleep, TIMER_ABSTIME)
// in slices of at most kSlice_s, so that a stop request is seen within one slice; never spins.
#include <atomic>
#include <cstddef>

namespace rivermap::replay {

struct Lateness {
  std::size_t messages = 0;
  double sum_s = 0.0, max_s = 0.0;  ///< how long after its deadline each message was released
  double mean_s() const { return messages > 0 ? sum_s / static_cast<double>(messages) : 0.0; }
};

class Pacer {
 public:
  static constexpr double kSlice_s = 0.05;

  /// `rate` > 0: 2 plays twice as fast as recorded.
  explicit Pacer(double rate) : rate_(rate) {}

  /// Playback time 0 is `delay_s` from now (a client may come up meanwhile).
  void start(double delay_s = 0.0);
  /// Sleeps until playback time `playback_s` [s] is due; false when `stop` became true first.
  bool waitFor(double playback_s, const std::atomic<bool>& stop);
  /// Seconds since playback time 0 on the monotonic clock (negative before it).
  double elapsed_s() const;
  const Lateness& lateness() const { return lateness_; }

 private:
  double rate_;
  double start_s_ = 0.0;  ///< CLOCK_MONOTONIC [s]
  Lateness lateness_;
};

/// CLOCK_MONOTONIC [s].
double monotonicNow_s();

}  // namespace rivermap::replay
