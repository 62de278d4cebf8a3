#pragma once
// Per-boat admission of relocalization requests: a token bucket per boat (rate and burst), so that one boat
// that uploads far above its rate (a bug, a replay at the wrong speed, an attack by an enrolled boat) gets a
// fair share of the workers and no more, and the others keep their latency. Bounded: at most kMaxBoats
// buckets; a bucket idle for a minute is forgotten.
#include <cstdint>
#include <map>
#include <string>

namespace rivermap::service {

struct UploadThrottleConfig {
  double max_rate_hz = 1.0;  ///< a boat's sustained uploads per second (the default client uploads every 10 s)
  double burst = 3.0;        ///< uploads a boat may send at once after a quiet while
};

class UploadThrottle {
 public:
  static constexpr std::size_t kMaxBoats = 4096;
  static constexpr double kForget_s = 60.0;

  explicit UploadThrottle(UploadThrottleConfig config) : config_(config) {}

  /// True when the boat's upload at `now_s` (steady clock) may be queued; false when it is over its rate.
  bool admit(const std::string& boat_id, double now_s);
  /// The boat's refused uploads it has not been told of, once `notice_period_s` has passed since it was last
  /// told (0 before that); the count starts again. The server answers one rejection per period, not one per upload.
  std::uint64_t refusedSinceLastNotice(const std::string& boat_id, double now_s, double notice_period_s);
  std::uint64_t refused() const { return refused_; }
  const UploadThrottleConfig& config() const { return config_; }

 private:
  struct Bucket {
    double tokens = 0.0;
    double updated_s = 0.0;
    double noticed_s = -1e9;
    std::uint64_t refused_unnoticed = 0;
  };
  void forgetIdle(double now_s);

  UploadThrottleConfig config_;
  std::map<std::string, Bucket> buckets_;
  std::uint64_t refused_ = 0;
};

}  // namespace rivermap::service
