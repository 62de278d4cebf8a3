#include "shared/eval/evaluation.hpp"

#include <string>

#include "shared/core/input_error.hpp"
#include "shared/io/section_labels_csv.hpp"

namespace rivermap::eval {

namespace {

bool inGroup(SectionGroup group, const std::vector<SectionLabel>& labels, double stamp_s) {
  if (group == SectionGroup::kAll) return true;
  return belongsTo(group, io::labelAt(labels, stamp_s));
}

template <typename Error>
std::vector<Error> selectGroup(const std::vector<Error>& errors, SectionGroup group,
                               const std::vector<SectionLabel>& labels, double Error::*stamp_s) {
  std::vector<Error> selected;
  for (const auto& error : errors)
    if (inGroup(group, labels, error.*stamp_s)) selected.push_back(error);
  return selected;
}

std::string describeSpan(const Trajectory& trajectory) {
  if (trajectory.empty()) return "no poses";
  return std::to_string(trajectory.front().stamp_s) + " .. " + std::to_string(trajectory.back().stamp_s) + " s";
}

std::vector<PoseErrorSample> poseSamples(const std::vector<MatchedPose>& matches,
                                         const std::vector<PositionError>& errors) {
  std::vector<PoseErrorSample> samples(matches.size());
  for (std::size_t k = 0; k < matches.size(); ++k)
    samples[k] = {matches[k].stamp_s, matches[k].T_map_est.translation(), errors[k].horizontal_m,
                  errors[k].vertical_m};
  return samples;
}

}  // namespace

EvaluationReport evaluate(const Trajectory& gt, const Trajectory& est, const std::vector<SectionLabel>& labels,
                          const EvaluationOptions& options) {
  Association association = associateByTime(gt, est, options.max_gt_gap_s);
  if (association.matches.empty())
    throw InputError("no estimated pose overlaps the ground truth in time (estimate " + describeSpan(est) +
                     ", ground truth " + describeSpan(gt) + ")");

  EvaluationReport report;
  report.alignment = options.alignment;
  report.max_gt_gap_s = options.max_gt_gap_s;
  report.estimate_count = est.size();
  report.matched_count = association.matches.size();
  report.unmatched_count = association.unmatched_count;
  if (options.alignment == Alignment::kSe3) {
    report.T_gt_est = estimateSe3Alignment(association.matches);
    applyAlignment(report.T_gt_est, association.matches);
  }

  const std::vector<PositionError> position_errors = positionErrors(association.matches);
  std::vector<std::vector<RelativeError>> relative_errors;
  for (const double distance_m : options.rpe_distances_m)
    relative_errors.push_back(relativeErrors(association.matches, distance_m));

  for (const SectionGroup group : kAllSectionGroups) {
    if (group != SectionGroup::kAll && labels.empty()) break;
    SectionReport section;
    section.group = group;
    section.ate = summarizeAte(selectGroup(position_errors, group, labels, &PositionError::stamp_s));
    for (std::size_t d = 0; d < options.rpe_distances_m.size(); ++d)
      section.rpe.push_back(summarizeRpe(
          selectGroup(relative_errors[d], group, labels, &RelativeError::start_stamp_s),
          options.rpe_distances_m[d]));
    report.sections.push_back(std::move(section));
  }
  report.samples = poseSamples(association.matches, position_errors);
  return report;
}

}  // namespace rivermap::eval
