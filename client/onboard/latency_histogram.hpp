#pragma once
// Quantiles of a latency over a long run in constant memory: counts in 0.1 ms bins up to 2 s, one overflow bin.
#include <array>
#include <cstddef>

namespace rivermap::onboard {

class LatencyHistogram {
 public:
  void add(double ms) {
    const double bin = ms / kBin_ms;
    counts_[bin < 0.0 ? 0 : bin >= kBins ? kBins : static_cast<std::size_t>(bin)] += 1;
    ++count_;
    if (ms > max_ms_) max_ms_ = ms;
  }
  /// The q-quantile [ms] (the upper edge of its bin); 0 without samples.
  double quantile(double q) const {
    if (count_ == 0) return 0.0;
    const auto target = static_cast<std::size_t>(q * static_cast<double>(count_ - 1));
    std::size_t seen = 0;
    for (std::size_t b = 0; b <= kBins; ++b)
      if ((seen += counts_[b]) > target) return b == kBins ? max_ms_ : (static_cast<double>(b) + 1.0) * kBin_ms;
    return max_ms_;
  }
  std::size_t count() const { return count_; }
  double max_ms() const { return max_ms_; }

 private:
  static constexpr double kBin_ms = 0.1;
  static constexpr std::size_t kBins = 20000;
  std::array<std::size_t, kBins + 1> counts_{};
  std::size_t count_ = 0;
  double max_ms_ = 0.0;
};

}  // namespace rivermap::onboard
