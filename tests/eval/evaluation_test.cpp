// The metrics against perturbations of known size: each test states the expected value and why.
#include "shared/eval/evaluation.hpp"

#include <gtest/gtest.h>

#include "shared/core/input_error.hpp"
#include "tests/eval/synthetic_trajectory.hpp"

namespace rivermap::eval {
namespace {

using test::arcTrajectory;
using test::pathLengthOf;
using test::perturbed;
using test::stampOf;

constexpr double kTight = 1e-9;

const SectionReport& section(const EvaluationReport& report, SectionGroup group) {
  for (const auto& s : report.sections)
    if (s.group == group) return s;
  throw std::logic_error("section missing: " + std::string(toString(group)));
}

Eigen::Isometry3d shifted(const Eigen::Isometry3d& pose, const Eigen::Vector3d& offset_m) {
  Eigen::Isometry3d result = pose;
  result.translation() += offset_m;
  return result;
}

// open_sky, then long_cover for poses [500, 700), then open_sky with a monotonous wall from pose 800.
std::vector<SectionLabel> coverLabels() {
  return {{stampOf(0), CoverKind::kOpenSky, false},
          {stampOf(500), CoverKind::kLongCover, false},
          {stampOf(700), CoverKind::kOpenSky, false},
          {stampOf(800), CoverKind::kOpenSky, true}};
}

TEST(Evaluation, ConstantEastOffsetIsTheHorizontalAte) {
  const Trajectory gt = arcTrajectory();
  const Trajectory est =
      perturbed(gt, [](int, const Eigen::Isometry3d& pose) { return shifted(pose, {0.05, 0.0, 0.0}); });
  const EvaluationReport report = evaluate(gt, est, {});
  ASSERT_EQ(report.sections.size(), 1u);  // no labels: "all" only
  const AteStats& ate = report.sections.front().ate;
  EXPECT_EQ(ate.horizontal_m.count, 1000u);
  EXPECT_NEAR(ate.horizontal_m.rmse, 0.05, kTight);
  EXPECT_NEAR(ate.horizontal_m.mean, 0.05, kTight);
  EXPECT_NEAR(ate.horizontal_m.median, 0.05, kTight);
  EXPECT_NEAR(ate.horizontal_m.max, 0.05, kTight);
  EXPECT_NEAR(ate.vertical_m.max, 0.0, kTight);
  EXPECT_NEAR(ate.full_m.rmse, 0.05, kTight);
  // A constant offset is no drift.
  EXPECT_NEAR(report.sections.front().rpe[0].horizontal_m.max, 0.0, 1e-6);
  EXPECT_EQ(report.unmatched_count, 0u);
}

TEST(Evaluation, VerticalOffsetUnderLongCoverShowsOnlyInThatSection) {
  const Trajectory gt = arcTrajectory();
  const Trajectory est = perturbed(gt, [](int k, const Eigen::Isometry3d& pose) {
    return k >= 500 && k < 700 ? shifted(pose, {0.0, 0.0, 0.2}) : pose;
  });
  const EvaluationReport report = evaluate(gt, est, coverLabels());
  ASSERT_EQ(report.sections.size(), 5u);
  const SectionReport& long_cover = section(report, SectionGroup::kLongCover);
  EXPECT_EQ(long_cover.ate.vertical_m.count, 200u);
  EXPECT_NEAR(long_cover.ate.vertical_m.rmse, 0.2, kTight);
  EXPECT_NEAR(long_cover.ate.vertical_m.mean, 0.2, kTight);
  EXPECT_NEAR(long_cover.ate.vertical_m.max, 0.2, kTight);
  EXPECT_NEAR(long_cover.ate.horizontal_m.max, 0.0, kTight);
  const SectionReport& open_sky = section(report, SectionGroup::kOpenSky);
  EXPECT_EQ(open_sky.ate.vertical_m.count, 800u);
  EXPECT_NEAR(open_sky.ate.vertical_m.max, 0.0, kTight);
  EXPECT_EQ(section(report, SectionGroup::kShortCover).ate.vertical_m.count, 0u);
  EXPECT_EQ(section(report, SectionGroup::kMonotonousWall).ate.vertical_m.count, 200u);
  EXPECT_NEAR(section(report, SectionGroup::kAll).ate.vertical_m.rmse, 0.2 * std::sqrt(0.2), kTight);
}

TEST(Evaluation, OnePercentScaleDriftGivesOnePercentRpe) {
  const Trajectory gt = arcTrajectory();
  const Eigen::Vector3d origin = gt.front().T_map_frame.translation();
  const Trajectory est = perturbed(gt, [&](int, const Eigen::Isometry3d& pose) {
    Eigen::Isometry3d result = pose;
    result.translation() = origin + 1.01 * (pose.translation() - origin);
    return result;
  });
  const EvaluationReport report = evaluate(gt, est, {});
  const auto& rpe = report.sections.front().rpe;
  ASSERT_EQ(rpe.size(), 2u);
  // The error is 1 % of the chord from i to j; the chord is 10.0-10.25 m (path steps are 0.25 m) ...
  EXPECT_DOUBLE_EQ(rpe[0].distance_m, 10.0);
  EXPECT_NEAR(rpe[0].horizontal_m.rmse, 0.1, 0.003);
  EXPECT_NEAR(rpe[0].horizontal_m.max, 0.1, 0.003);
  // ... and for 100 m of arc on 200 m radius it is 400 sin(0.25) = 98.96 m.
  EXPECT_DOUBLE_EQ(rpe[1].distance_m, 100.0);
  EXPECT_NEAR(rpe[1].horizontal_m.rmse, 0.99, 0.005);
  EXPECT_NEAR(rpe[1].horizontal_m.median, 1.0, 0.02);
  EXPECT_NEAR(rpe[1].rotation_deg.max, 0.0, 1e-6);
  // One pair per start pose that has 10 m (100 m) of path after it: 1000 poses minus 40-41 (400-401).
  EXPECT_NEAR(static_cast<double>(rpe[0].horizontal_m.count), 960.0, 1.0);
  EXPECT_NEAR(static_cast<double>(rpe[1].horizontal_m.count), 600.0, 1.0);
}

TEST(Evaluation, YawDriftGivesRotationalRpe) {
  const Trajectory gt = arcTrajectory();
  constexpr double kDriftDegPerM = 0.1;
  const Trajectory est = perturbed(gt, [](int k, const Eigen::Isometry3d& pose) {
    Eigen::Isometry3d result = pose;
    const double yaw_rad = kDriftDegPerM * pathLengthOf(k) * M_PI / 180.0;
    result.linear() = pose.linear() * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return result;
  });
  const EvaluationReport report = evaluate(gt, est, {});
  const auto& rpe = report.sections.front().rpe;
  // Yaw about the vertical commutes with the path's own yaw, so the error is the drift over 10-10.25 m.
  EXPECT_NEAR(rpe[0].rotation_deg.rmse, 1.0, 0.03);
  EXPECT_NEAR(rpe[1].rotation_deg.rmse, 10.0, 0.03);
  EXPECT_NEAR(report.sections.front().ate.full_m.max, 0.0, kTight);  // positions are untouched
}

TEST(Evaluation, Se3AlignmentRemovesARigidTransform) {
  const Trajectory gt = arcTrajectory();
  Eigen::Isometry3d T_slam_map = Eigen::Isometry3d::Identity();
  T_slam_map.linear() = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
  T_slam_map.translation() = Eigen::Vector3d(120.0, -40.0, 3.0);
  const Trajectory est = perturbed(gt, [&](int, const Eigen::Isometry3d& pose) { return T_slam_map * pose; });

  EXPECT_GT(evaluate(gt, est, {}).sections.front().ate.horizontal_m.rmse, 10.0);
  EvaluationOptions options;
  options.alignment = Alignment::kSe3;
  const EvaluationReport report = evaluate(gt, est, {}, options);
  EXPECT_EQ(report.alignment, Alignment::kSe3);
  EXPECT_LT(report.sections.front().ate.full_m.max, 1e-6);
  EXPECT_TRUE(report.T_gt_est.isApprox(T_slam_map.inverse(), 1e-9));
  EXPECT_LT(report.sections.front().rpe[1].rotation_deg.max, 1e-6);
}

TEST(Evaluation, UnmatchedEstimatesAreReported) {
  const Trajectory gt = arcTrajectory(500);
  const Trajectory est = arcTrajectory(600);  // the last 100 poses are after the GT ends
  const EvaluationReport report = evaluate(gt, est, {});
  EXPECT_EQ(report.estimate_count, 600u);
  EXPECT_EQ(report.matched_count, 500u);
  EXPECT_EQ(report.unmatched_count, 100u);
  EXPECT_EQ(report.samples.size(), 500u);
}

TEST(Evaluation, GtGapLeavesEstimatesUnmatchedButKeepsTheRest) {
  const Trajectory full = arcTrajectory();
  Trajectory gt;
  for (const auto& pose : full)
    if (pose.stamp_s < stampOf(400) || pose.stamp_s > stampOf(419)) gt.push_back(pose);
  const Trajectory est =
      perturbed(full, [](int, const Eigen::Isometry3d& pose) { return shifted(pose, {0.0, 0.05, 0.0}); });
  const EvaluationReport report = evaluate(gt, est, {});
  EXPECT_EQ(report.unmatched_count, 20u);
  EXPECT_NEAR(report.sections.front().ate.horizontal_m.max, 0.05, kTight);
}

TEST(Evaluation, NoOverlapInTimeIsAnInputError) {
  const Trajectory gt = arcTrajectory(100);
  Trajectory est = arcTrajectory(100);
  for (auto& pose : est) pose.stamp_s += 3600.0;
  EXPECT_THROW(evaluate(gt, est, {}), InputError);
}

TEST(Evaluation, RpePairsBelongToTheSectionOfTheirStart) {
  const Trajectory gt = arcTrajectory();
  const EvaluationReport report = evaluate(gt, gt, coverLabels());
  // Starts 500..699 are under long cover, all of which have 10 m of path after them.
  EXPECT_EQ(section(report, SectionGroup::kLongCover).rpe[0].horizontal_m.count, 200u);
}

}  // namespace
}  // namespace rivermap::eval
