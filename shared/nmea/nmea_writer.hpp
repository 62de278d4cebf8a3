#pragma once
// Writing NMEA 0183 sentences from fixes (the simulator's logs). Each function returns one sentence with its
// checksum and without a line ending. Latitude and longitude carry 8 decimals of minutes (< 1e-10 degree
// rounding), altitudes 4 decimals, times milliseconds; fields that are NaN (or -1) are left empty.
// The time comes from stamp_s when it is finite, else from time_of_day_s, so all sentences of a fix share it.
// The talker is fix.talker when it is two letters, else "GN".
#include <string>

#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::nmea {

std::string formatGga(const GnssFix& fix);  ///< quality = kind; altitude, geoid separation, dgps age
std::string formatRmc(const GnssFix& fix);  ///< date from stamp_s (empty when NaN); mode letter from kind
std::string formatGst(const GnssFix& fix);  ///< rms and 1-sigma latitude/longitude/altitude; no ellipse
std::string formatHdt(const GnssFix& fix);  ///< true heading

}  // namespace rivermap::nmea
