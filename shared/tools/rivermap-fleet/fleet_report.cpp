#include "shared/tools/rivermap-fleet/fleet_report.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/report_json.hpp"
#include "shared/io/tum_trajectory.hpp"

namespace rivermap::fleet {
namespace {

struct CorrectionSummary {
  std::size_t answered = 0, ok = 0, applied = 0;
  std::vector<double> latency_ms;
};

// The client's corrections CSV: request_id,scan_stamp_s,latency_ms,server_ms,status,verdict,...
CorrectionSummary readCorrections(const std::filesystem::path& csv) {
  CorrectionSummary s;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string request, stamp, latency, server, status, verdict;
    for (std::string* field : {&request, &stamp, &latency, &server, &status, &verdict}) std::getline(fields, *field, ',');
    ++s.answered;
    if (status == "ok") ++s.ok;
    if (verdict == "applied") ++s.applied;
    if (!latency.empty() && latency[0] != '-') s.latency_ms.push_back(std::stod(latency));
  }
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

double rmseOf(const eval::EvaluationReport& report, eval::SectionGroup group, bool vertical = false) {
  for (const auto& s : report.sections)
    if (s.group == group) return vertical ? s.ate.vertical_m.rmse : s.ate.horizontal_m.rmse;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void printHeader(std::FILE* out) {
  std::fprintf(out, "%-8s %-12s %7s %7s %7s %8s %9s %9s | %8s %8s %8s %8s %8s\n", "boat", "pass", "sweeps", "answers", "ok",
               "applied", "p50 [ms]", "p99 [ms]", "all [m]", "open", "short", "long", "vert");
}

bool printBoatRow(std::FILE* out, const std::string& boat, const std::filesystem::path& pass_dir,
                  const std::filesystem::path& trajectory, const std::filesystem::path& eval_json) {
  const auto pass = dataset::PassDataset::open(pass_dir);
  const auto est = io::readTum(trajectory);
  if (est.empty()) {
    std::fprintf(out, "%-8s %-12s placed no sweep\n", boat.c_str(), pass.manifest().pass.c_str());
    return false;
  }
  const auto report = eval::evaluate(pass.lidarGroundTruth(pass.manifest().lidars.front().name), est, pass.labels());
  eval::writeReportJson(eval_json, report);
  const auto corrections = readCorrections(trajectory.string() + ".corrections.csv");
  using eval::SectionGroup;
  std::fprintf(out, "%-8s %-12s %7zu %7zu %7zu %8zu %9.1f %9.1f | %8.3f %8.3f %8.3f %8.3f %8.3f\n", boat.c_str(),
               pass.manifest().pass.c_str(), est.size(), corrections.answered, corrections.ok, corrections.applied,
               quantile(corrections.latency_ms, 0.5), quantile(corrections.latency_ms, 0.99), rmseOf(report, SectionGroup::kAll),
               rmseOf(report, SectionGroup::kOpenSky), rmseOf(report, SectionGroup::kShortCover),
               rmseOf(report, SectionGroup::kLongCover), rmseOf(report, SectionGroup::kAll, true));
  return true;
}

void printFooter(std::FILE* out) {
  std::fprintf(out, "ATE: horizontal RMSE per section kind (vert: vertical RMSE over the pass); latency: upload to answer\n");
}

}  // namespace rivermap::fleet
