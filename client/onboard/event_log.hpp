#pragma once
// The sensor events a run handled, in its order (<trajectory>.events.csv): each sweep (its LiDAR, its stamp to
// the last bit) and each GNSS epoch with every field as the boat received it (from gpsd's reports, which round
// differently from the NMEA log). With the pass's sweeps this is everything the localization saw, so a replay of
// it (rivermap-client --event-order) reproduces a live run exactly, late epochs and dropped sweeps included.
#include <filesystem>
#include <string>
#include <vector>

#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::onboard {

struct LoggedEvent {
  double host_s = 0.0;  ///< monotonic host time since the run's first event, when the sweep or epoch was there
  bool sweep = false;   ///< a LiDAR sweep (lidar, stamp_s), else a GNSS epoch (fix)
  std::string lidar;
  double stamp_s = 0.0;  ///< the sweep's first firing or the epoch's time (UTC s)
  nmea::GnssFix fix;
};

/// The header line (with its newline).
const char* eventLogHeader();
/// One row (with its newline) into `line`; epochs without a time are the caller's to leave out.
void formatEventRow(double host_s, const std::string* lidar, double sweep_stamp_s, const nmea::GnssFix* fix, std::string& line);
/// Throws InputError naming the file, the line and the field.
std::vector<LoggedEvent> readEventLog(const std::filesystem::path& path);

}  // namespace rivermap::onboard
