// Paper step 2: the heading from a GNSS baseline on the tiny survey (within 1 deg while moving, refused while
// stopped or turning on the spot) and the initial LiDAR pose through the lever arm.
#include "client/positioning/heading_from_baseline.hpp"

#include <gtest/gtest.h>

#include "tests/positioning/tiny_pass.hpp"

namespace rivermap::positioning {
namespace {

using test::kDeg;
using test::TinyPass;

const StampedPose& truthAt(const Trajectory& truth, double stamp_s) {
  for (const StampedPose& p : truth)
    if (std::abs(p.stamp_s - stamp_s) < 1e-3) return p;
  throw std::runtime_error("no truth at stamp");
}

TEST(positioning_heading, WithinOneDegreeWhileMovingAndRefusedWhileStopped) {
  const TinyPass& pass = TinyPass::get();
  const OdometryTrajectory odo = test::simulateOdometry(pass.gt_lidar, {});
  std::vector<BaselinePoint> history;
  std::size_t valid = 0, short_baselines = 0, refused_stopped = 0, stopped_epochs = 0;
  double worst_deg = 0.0, worst_short_deg = 0.0;
  for (const GnssObservation& o : pass.observations) {
    if (!o.isFix() || o.stamp_s > odo.back().stamp_s) continue;
    Eigen::Isometry3d T_odom_antenna = odometryPoseAt(odo, o.stamp_s) * pass.extrinsics.T_body_lidar.inverse() *
                                       pass.extrinsics.T_body_antenna;
    history.push_back({o.stamp_s, o.p_map_antenna, o.sigma_horizontal_m, o.speed_mps, T_odom_antenna});
    const BaselineHeading h = latestBaselineHeading(history);
    const Eigen::Matrix3d R_true = truthAt(pass.gt_antenna, o.stamp_s).T_map_frame.linear();
    if (o.speed_mps < 0.3) {
      ++stopped_epochs;
      EXPECT_FALSE(h.valid) << o.stamp_s;
      refused_stopped += h.refusal == HeadingRefusal::kStopped ? 1 : 0;
      continue;
    }
    if (!h.valid) continue;
    ++valid;
    const double e_deg = std::abs(wrapAngle(h.heading_rad - yawOf(R_true))) / kDeg;
    // 1 deg from a 5 m baseline on. Shorter ones (right after the start, after the stop's turn, after a
    // FLOAT gap) carry the FIX noise: sqrt(2) * 2.1 cm / 2 m = 0.85 deg 1-sigma at the 2 m minimum.
    const bool long_baseline = h.baseline_m >= 5.0;
    EXPECT_LT(e_deg, long_baseline ? 1.0 : 2.5) << o.stamp_s << " baseline " << h.baseline_m;
    (long_baseline ? worst_deg : worst_short_deg) = std::max(long_baseline ? worst_deg : worst_short_deg, e_deg);
    short_baselines += long_baseline ? 0 : 1;
  }
  std::cout << "heading from baseline: " << valid << " valid epochs, worst error " << worst_deg
            << " deg (baseline >= 5 m), " << worst_short_deg << " deg on " << short_baselines << " shorter; "
            << refused_stopped << " of " << stopped_epochs << " stopped epochs refused as stopped\n";
  EXPECT_GT(valid, 300u);
  EXPECT_GT(stopped_epochs, 10u);  // the tiny survey's 6 s stop
  EXPECT_EQ(refused_stopped, stopped_epochs);
}

TEST(positioning_heading, RefusesShortBaselinesTurnsAndOldPoints) {
  BaselinePoint a{0.0, Eigen::Vector3d(0, 0, 0), 0.02, 2.5, Eigen::Isometry3d::Identity()};
  BaselinePoint b{2.0, Eigen::Vector3d(5, 0, 0), 0.02, 2.5, Eigen::Isometry3d::Identity()};
  BaselineHeading h = headingFromBaseline(a, b);
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(h.baseline_m, 5.0, 1e-12);
  // Turning on the spot: the odometry turned 15 deg between the points.
  b.T_odom_antenna->linear() = rotZ(15 * kDeg);
  EXPECT_EQ(headingFromBaseline(a, b).refusal, HeadingRefusal::kTurningOnTheSpot);
  b.T_odom_antenna->linear().setIdentity();
  b.speed_mps = 0.1;
  EXPECT_EQ(headingFromBaseline(a, b).refusal, HeadingRefusal::kStopped);
  b.speed_mps = 2.5;
  b.p_map_antenna.x() = 1.5;
  b.stamp_s = 0.5;
  EXPECT_EQ(headingFromBaseline(a, b).refusal, HeadingRefusal::kShortBaseline);
  b.stamp_s = 20.0;
  b.p_map_antenna.x() = 50.0;
  EXPECT_EQ(headingFromBaseline(a, b).refusal, HeadingRefusal::kOutsideWindow);
  // Without odometry the heading is the baseline's direction.
  a.T_odom_antenna.reset();
  BaselinePoint c{2.0, Eigen::Vector3d(0, 4, 0), 0.02, 2.0, std::nullopt};
  h = headingFromBaseline(a, c);
  ASSERT_TRUE(h.valid);
  EXPECT_NEAR(h.heading_rad, M_PI / 2, 1e-12);
}

TEST(positioning_heading, InitialLidarPoseThroughTheLeverArm) {
  const TinyPass& pass = TinyPass::get();
  const StampedPose& antenna = pass.gt_antenna[50];
  const StampedPose& lidar = truthAt(pass.gt_lidar, antenna.stamp_s);
  const Eigen::Matrix3d R = antenna.T_map_frame.linear();
  const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = -std::asin(R(2, 0));
  const Eigen::Isometry3d T = initialLidarPose(antenna.T_map_frame.translation(), yawOf(R),
                                               pass.extrinsics.T_body_antenna, pass.extrinsics.T_body_lidar, roll, pitch);
  EXPECT_LT((T.translation() - lidar.T_map_frame.translation()).norm(), 2e-3);  // TUM rounds to 0.1 mm
  EXPECT_LT(Eigen::AngleAxisd(T.linear().transpose() * lidar.T_map_frame.linear()).angle(), 1e-4);
  // Level by default: roll/pitch of up to 3 deg move the LiDAR by a few cm over the 1 m lever arm.
  const Eigen::Isometry3d level = initialLidarPose(antenna.T_map_frame.translation(), yawOf(R),
                                                   pass.extrinsics.T_body_antenna, pass.extrinsics.T_body_lidar);
  EXPECT_LT((level.translation() - lidar.T_map_frame.translation()).norm(), 0.06);
}

}  // namespace
}  // namespace rivermap::positioning
