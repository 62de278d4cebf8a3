#include "shared/eval/report_json.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "shared/io/atomic_file.hpp"

namespace rivermap::eval {

namespace {

nlohmann::json number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

nlohmann::json statsToJson(const ErrorStats& stats, const std::string& unit) {
  return {{"count", stats.count},
          {"rmse_" + unit, number(stats.rmse)},
          {"mean_" + unit, number(stats.mean)},
          {"median_" + unit, number(stats.median)},
          {"max_" + unit, number(stats.max)}};
}

nlohmann::json rpeToJson(const RpeStats& rpe) {
  return {{"distance_m", rpe.distance_m},
          {"horizontal", statsToJson(rpe.horizontal_m, "m")},
          {"translation_3d", statsToJson(rpe.full_m, "m")},
          {"rotation", statsToJson(rpe.rotation_deg, "deg")}};
}

nlohmann::json sectionToJson(const SectionReport& section) {
  nlohmann::json rpe = nlohmann::json::array();
  for (const auto& stats : section.rpe) rpe.push_back(rpeToJson(stats));
  return {{"ate",
           {{"horizontal", statsToJson(section.ate.horizontal_m, "m")},
            {"vertical", statsToJson(section.ate.vertical_m, "m")},
            {"position_3d", statsToJson(section.ate.full_m, "m")}}},
          {"rpe", rpe}};
}

nlohmann::json transformToJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d t = T.translation();
  return {{"translation_m", {t.x(), t.y(), t.z()}}, {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

}  // namespace

nlohmann::json reportToJson(const EvaluationReport& report) {
  nlohmann::json sections = nlohmann::json::object();
  for (const auto& section : report.sections) sections[std::string(toString(section.group))] = sectionToJson(section);
  return {{"alignment", std::string(toString(report.alignment))},
          {"T_gt_est", transformToJson(report.T_gt_est)},
          {"max_gt_gap_s", report.max_gt_gap_s},
          {"estimate_pose_count", report.estimate_count},
          {"matched_pose_count", report.matched_count},
          {"unmatched_pose_count", report.unmatched_count},
          {"sections", sections}};
}

void writeReportJson(const std::filesystem::path& path, const EvaluationReport& report) {
  io::writeFileAtomically(path, reportToJson(report).dump(2) + "\n");
}

}  // namespace rivermap::eval
