#pragma once
// Seeds of the simulator's independent random streams (route, GNSS, each sweep, each sensor's mounting), so
// that the output does not depend on threads, and is the same in every standard library as far as the seeds go.
#include <cstdint>
#include <string>

namespace rivermap::sim {

inline std::uint64_t mixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  return x ^ (x >> 29);
}

/// FNV-1a: a name hash that is the same in every standard library (std::hash is not).
inline std::uint64_t stableHash(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace rivermap::sim
