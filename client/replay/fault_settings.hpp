#pragma once
// Faults a replay can inject for the tests of a live client; all of them deterministic for a given seed. Times
// are playback seconds: stream time since the first message played (after PlaySettings::from_s).
#include <cstdint>
#include <string>
#include <vector>

namespace rivermap::replay {

/// The name the GNSS log's stream goes by in faults and reports.
inline const std::string kGnssStreamName = "gnss";

struct SilenceWindow {
  std::string stream;   ///< a LiDAR's name, or kGnssStreamName
  double from_s = 0.0;  ///< nothing from the stream in [from_s, to_s) [playback s]
  double to_s = 0.0;
};

struct ClockJump {
  std::string lidar;
  double at_s = 0.0;    ///< from this playback time on [s]
  double jump_s = 0.0;  ///< added to the packets' microseconds past the hour (wrapping at the hour) [s]
};

struct FaultSettings {
  std::uint64_t seed = 1;
  double drop_fraction = 0.0;        ///< of LiDAR data packets, dropped at random [0, 1]
  double reorder_probability = 0.0;  ///< a data packet swaps places with the next one [0, 1]
  std::vector<SilenceWindow> silences;
  std::vector<ClockJump> clock_jumps;
};

/// Throws InputError naming the option (--drop, --reorder, --lidar-silence, --gnss-silence, --clock-jump) for
/// a probability outside [0, 1], a window that ends before it starts, or a stream not among `lidars` / gnss.
void validateFaults(const FaultSettings& faults, const std::vector<std::string>& lidars, bool has_gnss);

}  // namespace rivermap::replay
