#pragma once
// The whole evaluation of one estimated trajectory against ground truth: association, optional alignment,
// ATE and RPE, per section. Pure: the caller reads the files and writes the outputs.
#include <cstddef>
#include <vector>

#include "shared/core/section_kind.hpp"
#include "shared/core/trajectory.hpp"
#include "shared/eval/absolute_trajectory_error.hpp"
#include "shared/eval/alignment.hpp"
#include "shared/eval/relative_pose_error.hpp"
#include "shared/eval/section_group.hpp"

namespace rivermap::eval {

struct EvaluationOptions {
  Alignment alignment = Alignment::kNone;
  std::vector<double> rpe_distances_m = {10.0, 100.0};
  double max_gt_gap_s = kDefaultMaxGtGap_s;
};

struct SectionReport {
  SectionGroup group = SectionGroup::kAll;
  AteStats ate;
  std::vector<RpeStats> rpe;  ///< one per EvaluationOptions::rpe_distances_m, in that order
};

/// Per-pose errors kept for plotting; positions after alignment.
struct PoseErrorSample {
  double stamp_s = 0.0;
  Eigen::Vector3d est_position_m = Eigen::Vector3d::Zero();
  double horizontal_m = 0.0;
  double vertical_m = 0.0;
};

struct EvaluationReport {
  Alignment alignment = Alignment::kNone;
  double max_gt_gap_s = kDefaultMaxGtGap_s;
  std::size_t estimate_count = 0;
  std::size_t matched_count = 0;
  std::size_t unmatched_count = 0;
  Eigen::Isometry3d T_gt_est = Eigen::Isometry3d::Identity();  ///< the alignment applied (identity for none)
  std::vector<SectionReport> sections;  ///< "all" first; the label groups only when labels were given
  std::vector<PoseErrorSample> samples;
};

/// Throws InputError when no estimated pose can be matched to GT (no overlap in time). `labels` may be
/// empty; otherwise it must be sorted by time and each pose belongs to the label in force at its stamp.
EvaluationReport evaluate(const Trajectory& gt, const Trajectory& est, const std::vector<SectionLabel>& labels,
                          const EvaluationOptions& options = {});

}  // namespace rivermap::eval
