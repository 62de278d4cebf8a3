#pragma once
// The GNSS solution kind over time, the background of the error plot: it shows whether a large error came
// with a lost RTK fix. Kept as plain (stamp, kind) pairs so the plot does not depend on the NMEA reader.
#include <vector>

#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::eval {

struct GnssEpoch {
  double stamp_s = 0.0;  ///< UTC seconds since the Unix epoch
  nmea::SolutionKind kind = nmea::SolutionKind::kNone;
};

using GnssTimeline = std::vector<GnssEpoch>;

/// How the plot groups the solution kinds: a shade per quality class, from best to none.
enum class GnssQuality { kRtkFixed, kRtkFloat, kCode, kNone };

constexpr GnssQuality qualityOf(nmea::SolutionKind kind) {
  switch (kind) {
    case nmea::SolutionKind::kRtkFixed: return GnssQuality::kRtkFixed;
    case nmea::SolutionKind::kRtkFloat: return GnssQuality::kRtkFloat;
    case nmea::SolutionKind::kSingle:
    case nmea::SolutionKind::kDgps:
    case nmea::SolutionKind::kPps: return GnssQuality::kCode;
    default: return GnssQuality::kNone;  // no fix, dead reckoning, manual or simulated input: not a measurement
  }
}

}  // namespace rivermap::eval
