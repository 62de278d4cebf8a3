#pragma once
// The two clocks every program needs, once: a monotonic one for durations and deadlines (never jumps), and
// UTC for stamps that leave the process.
#include <chrono>

namespace rivermap {

/// Seconds on the monotonic clock (std::chrono::steady_clock): only differences mean anything.
inline double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// UTC seconds since the Unix epoch (the host's clock, which NTP or a GNSS receiver may step).
inline double utcSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace rivermap
