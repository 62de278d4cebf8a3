#pragma once
// An NMEA sentence moved in time: the UTC time of day (GGA, RMC, GST, GLL, GNS, ZDA) and the date (RMC, ZDA)
// rewritten `shift_s` later, with the digits the sentence had, and the checksum recomputed. A sentence
// without a date wraps its time of day at midnight. Anything else (other types, empty time fields) is
// returned as it was. For replaying a recording more than once on a clock that runs on (--loops).
#include <string>
#include <string_view>

namespace rivermap::replay {

/// `sentence` may end in CR LF (kept). `shift_s` is rounded to the time field's resolution.
std::string shiftNmeaTime(std::string_view sentence, double shift_s);

}  // namespace rivermap::replay
