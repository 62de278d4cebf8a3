#include "shared/eval/pose_interpolation.hpp"
#include "shared/eval/trajectory_association.hpp"

#include <gtest/gtest.h>

#include "tests/eval/synthetic_trajectory.hpp"

namespace rivermap::eval {
namespace {

using test::arcTrajectory;
using test::stampOf;

Trajectory withoutIndices(const Trajectory& trajectory, int first, int last) {
  Trajectory result;
  for (int k = 0; k < static_cast<int>(trajectory.size()); ++k)
    if (k < first || k > last) result.push_back(trajectory[static_cast<std::size_t>(k)]);
  return result;
}

TEST(PoseInterpolation, LinearPositionAndSlerpRotationBetweenSamples) {
  Trajectory two(2);
  two[0].stamp_s = 10.0;
  two[1].stamp_s = 10.2;
  two[1].T_map_frame.translation() = Eigen::Vector3d(1.0, 2.0, -4.0);
  two[1].T_map_frame.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto pose = interpolatePose(two, 10.05, 0.25);
  ASSERT_TRUE(pose.has_value());
  EXPECT_TRUE(pose->translation().isApprox(Eigen::Vector3d(0.25, 0.5, -1.0), 1e-9));
  const Eigen::AngleAxisd rotation(pose->rotation());
  EXPECT_NEAR(rotation.angle(), 0.1, 1e-9);
  EXPECT_NEAR(rotation.axis().z(), 1.0, 1e-9);
}

TEST(PoseInterpolation, NothingOutsideTheSpanOrAcrossALongGap) {
  Trajectory two(2);
  two[0].stamp_s = 10.0;
  two[1].stamp_s = 10.3;
  EXPECT_FALSE(interpolatePose(two, 9.99, 0.25).has_value());
  EXPECT_FALSE(interpolatePose(two, 10.31, 0.25).has_value());
  EXPECT_FALSE(interpolatePose(two, 10.15, 0.25).has_value());
  // The samples themselves stay usable at the ends of a gap.
  EXPECT_TRUE(interpolatePose(two, 10.0, 0.25).has_value());
  EXPECT_TRUE(interpolatePose(two, 10.3, 0.25).has_value());
}

TEST(Association, EstimatesOutsideTheGtSpanAreCountedAsUnmatched) {
  const Trajectory gt = arcTrajectory(200);
  Trajectory est;
  for (int k = -5; k < 203; ++k) est.push_back({stampOf(k), test::arcPose(test::pathLengthOf(k))});
  const Association association = associateByTime(gt, est);
  EXPECT_EQ(association.matches.size(), 200u);
  EXPECT_EQ(association.unmatched_count, 8u);
  EXPECT_DOUBLE_EQ(association.matches.front().stamp_s, gt.front().stamp_s);
}

TEST(Association, ShortGtGapsAreBridgedLongOnesAreNot) {
  const Trajectory full = arcTrajectory(400);
  // A 0.2 s gap (one sample dropped), a 0.3 s gap (two dropped) and a 1.1 s gap (ten dropped).
  Trajectory gt = withoutIndices(withoutIndices(withoutIndices(full, 300, 309), 200, 201), 100, 100);
  const Association association = associateByTime(gt, full);
  EXPECT_EQ(association.unmatched_count, 12u);
  EXPECT_EQ(association.matches.size(), 388u);
  // The bridged pose lies on the chord of a 0.5 m arc of 200 m radius: 0.16 mm inside the arc.
  const auto& bridged = association.matches[100];
  EXPECT_DOUBLE_EQ(bridged.stamp_s, stampOf(100));
  EXPECT_LT((bridged.T_map_gt.translation() - full[100].T_map_frame.translation()).norm(), 2e-4);
  EXPECT_TRUE(bridged.T_map_gt.linear().isApprox(full[100].T_map_frame.linear(), 1e-9));
}

TEST(Association, ToleranceIsAParameter) {
  const Trajectory full = arcTrajectory(50);
  const Trajectory gt = withoutIndices(full, 20, 21);
  EXPECT_EQ(associateByTime(gt, full, 0.25).unmatched_count, 2u);
  EXPECT_EQ(associateByTime(gt, full, 0.5).unmatched_count, 0u);
}

}  // namespace
}  // namespace rivermap::eval
