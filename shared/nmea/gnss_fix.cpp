#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::nmea {

std::string_view toString(SolutionKind kind) {
  switch (kind) {
    case SolutionKind::kNone: return "none";
    case SolutionKind::kSingle: return "single";
    case SolutionKind::kDgps: return "dgps";
    case SolutionKind::kPps: return "pps";
    case SolutionKind::kRtkFixed: return "rtk_fixed";
    case SolutionKind::kRtkFloat: return "rtk_float";
    case SolutionKind::kDeadReckoning: return "dead_reckoning";
    case SolutionKind::kManual: return "manual";
    case SolutionKind::kSimulated: return "simulated";
  }
  return "none";
}

}  // namespace rivermap::nmea
