#pragma once
// The report as JSON for scripts and dashboards: every number, units in the key names (rmse_m, rmse_deg),
// empty statistics as null.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "shared/eval/evaluation.hpp"

namespace rivermap::eval {

nlohmann::json reportToJson(const EvaluationReport& report);

/// Writes reportToJson(report), indented, atomically.
void writeReportJson(const std::filesystem::path& path, const EvaluationReport& report);

}  // namespace rivermap::eval
