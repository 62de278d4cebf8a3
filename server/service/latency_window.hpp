#pragma once
// Latency percentiles over a sliding time window (the server's health reports p50 / p99 of the last minute).
#include <algorithm>
#include <deque>
#include <mutex>
#include <utility>
#include <vector>

namespace rivermap::service {

class LatencyWindow {
 public:
  explicit LatencyWindow(double window_s = 60.0) : window_s_(window_s) {}

  void add(double now_s, double latency_ms) {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.emplace_back(now_s, latency_ms);
    while (!samples_.empty() && samples_.front().first < now_s - window_s_) samples_.pop_front();
  }
  /// The q-quantile (0..1) of the window's latencies [ms]; 0 when empty.
  double quantile(double q) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_.empty()) return 0.0;
    scratch_.clear();
    for (const auto& s : samples_) scratch_.push_back(s.second);
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(scratch_.size() - 1) + 0.5);
    std::nth_element(scratch_.begin(), scratch_.begin() + k, scratch_.end());
    return scratch_[static_cast<std::size_t>(k)];
  }

 private:
  double window_s_;
  mutable std::mutex mutex_;
  std::deque<std::pair<double, double>> samples_;
  mutable std::vector<double> scratch_;
};

}  // namespace rivermap::service
