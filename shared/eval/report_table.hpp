#pragma once
// The report as a fixed-width text table for a terminal: one row per section, errors in metres.
#include <string>

#include "shared/eval/evaluation.hpp"

namespace rivermap::eval {

/// A summary line (matched/unmatched poses, alignment), then columns ATE horizontal RMSE/mean/median/max,
/// ATE vertical RMSE/max, RPE horizontal RMSE per distance, pose count. Empty statistics print as "-".
std::string formatReportTable(const EvaluationReport& report);

}  // namespace rivermap::eval
