#pragma once
// Seeded draws for the faults: the same seed gives the same faults on every platform (std::mt19937_64 is
// specified bit for bit; the standard's distributions are not, so the fraction is made here).
#include <cstdint>
#include <random>

namespace rivermap::replay {

class RandomFraction {
 public:
  /// `stream` tells apart generators of one seed (one per stream and fault).
  RandomFraction(std::uint64_t seed, std::uint64_t stream) : engine_(seed ^ (0x9E3779B97F4A7C15ull * (stream + 1))) {}
  /// Uniform in [0, 1), 53 bits.
  double next() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// True with probability `p`.
  bool chance(double p) { return p > 0.0 && next() < p; }

 private:
  std::mt19937_64 engine_;
};

}  // namespace rivermap::replay
