#pragma once
// The time of every line of an NMEA 0183 log, for playing it as the receiver sent it. A line's stamp is its
// own time of day (GGA, GNS, RMC, GST, ZDA) on the date of the last RMC or ZDA (or, before the first, the
// first one's date), rolling over to the next day when the time of day jumps back by more than 12 h, as
// nmea::NmeaParser dates epochs. A line without a time (GSV, GSA, HDT, ...; or with a bad checksum) goes with
// the line before it; lines before the first timed one go with that one. Blank and '#' lines are left out.
#include <filesystem>
#include <string>
#include <vector>

namespace rivermap::replay {

struct StampedLine {
  double stamp_s = 0.0;  ///< UTC seconds since the Unix epoch
  std::string text;      ///< the line as in the log, without its line ending
};

/// Throws InputError naming the file when it cannot be read or has no timed line or no date (RMC / ZDA).
std::vector<StampedLine> readStampedNmeaLines(const std::filesystem::path& log);

}  // namespace rivermap::replay
