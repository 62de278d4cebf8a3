#include "shared/eval/report_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace rivermap::eval {

namespace {

constexpr int kNameWidth = 16;
constexpr int kValueWidth = 9;

std::string cell(double value) {
  char buffer[32];
  if (std::isnan(value))
    std::snprintf(buffer, sizeof(buffer), "%*s", kValueWidth, "-");
  else
    std::snprintf(buffer, sizeof(buffer), "%*.3f", kValueWidth, value);
  return buffer;
}

std::string cell(const std::string& text) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%*s", kValueWidth, text.c_str());
  return buffer;
}

std::string nameCell(const std::string& text) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%-*s", kNameWidth, text.c_str());
  return buffer;
}

std::string distanceLabel(double distance_m) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%gm", distance_m);
  return buffer;
}

std::string summaryLine(const EvaluationReport& report) {
  std::ostringstream out;
  out << "matched " << report.matched_count << " of " << report.estimate_count << " estimated poses ("
      << report.unmatched_count << " unmatched: outside the ground-truth span or in a GT gap >= "
      << report.max_gt_gap_s << " s); alignment " << toString(report.alignment) << "\n";
  return out.str();
}

// `text` centred in `width` columns (left-biased), so a group title sits over its columns.
std::string centred(const std::string& text, int width) {
  const int pad = std::max(0, width - static_cast<int>(text.size()));
  return std::string(static_cast<std::size_t>(pad / 2), ' ') + text +
         std::string(static_cast<std::size_t>(pad - pad / 2), ' ');
}

std::string columnLine(const std::vector<RpeStats>& rpe) {
  std::string column_line = nameCell("section") + cell("rmse") + cell("mean") + cell("median") + cell("max") +
                            "  " + cell("rmse") + cell("max") + "  ";
  for (const auto& stats : rpe) column_line += cell(distanceLabel(stats.distance_m));
  return column_line + cell("count") + "\n";
}

std::string headerLines(const std::vector<RpeStats>& rpe) {
  const int rpe_width = std::max(1, static_cast<int>(rpe.size())) * kValueWidth;
  const std::string group_line = nameCell("") + centred("ATE horizontal [m]", 4 * kValueWidth) + "  " +
                                 centred("ATE vert. [m]", 2 * kValueWidth) + "  " +
                                 centred("RPE h RMSE [m]", rpe_width);
  return group_line.substr(0, group_line.find_last_not_of(' ') + 1) + "\n" + columnLine(rpe);
}

std::string sectionRow(const SectionReport& section) {
  const AteStats& ate = section.ate;
  std::string row = nameCell(std::string(toString(section.group))) + cell(ate.horizontal_m.rmse) +
                    cell(ate.horizontal_m.mean) + cell(ate.horizontal_m.median) + cell(ate.horizontal_m.max) +
                    "  " + cell(ate.vertical_m.rmse) + cell(ate.vertical_m.max) + "  ";
  for (const auto& stats : section.rpe) row += cell(stats.horizontal_m.rmse);
  row += cell(std::to_string(ate.horizontal_m.count)) + "\n";
  return row;
}

}  // namespace

std::string formatReportTable(const EvaluationReport& report) {
  std::string table = summaryLine(report);
  if (report.sections.empty()) return table;
  table += headerLines(report.sections.front().rpe);
  for (const auto& section : report.sections) table += sectionRow(section);
  return table;
}

}  // namespace rivermap::eval
