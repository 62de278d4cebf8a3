// Shore corrections applied by scan time: a correction for a scan 2 s old fixes the current pose exactly
// when the odometry's error is rigid; a correction far outside both covariances is refused; scan times
// outside the odometry history are refused; the boat's covariance grows with distance and resets.
#include <gtest/gtest.h>

#include <cmath>

#include "client/positioning/map_correction.hpp"

namespace rivermap::positioning {
namespace {

Eigen::Isometry3d pose(double x, double y, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << x, y, 1.8;
  return T;
}

// The boat sails along a gentle arc at 1 m/s; its odometry frame is off from the map by a rigid error.
struct Voyage {
  Eigen::Isometry3d truth(double t) const { return pose(t, 0.002 * t * t, 0.004 * t); }
  // x, y and yaw only: the odom frame is gravity-aligned at the water's height.
  Eigen::Isometry3d T_odom_map = Eigen::Translation3d(0.4, -0.3, 0.0) * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d odometry(double t) const { return T_odom_map * truth(t); }
};

TEST(positioning_map_correction, OldScanCorrectsTheCurrentPoseByDelayCompensation) {
  Voyage voyage;
  // The odometry error here is large (0.5 m, 1.1 deg): open the gate, this test is about the arithmetic.
  MapCorrectionConfig config;
  config.gate_chi2 = 1e9;
  MapCorrector corrector(config);
  for (int k = 0; k <= 301; ++k) corrector.addOdometry(0.1 * k, voyage.odometry(0.1 * k));
  const double now = 30.0;
  EXPECT_GT((corrector.mapPose(voyage.odometry(now)).translation() - voyage.truth(now).translation()).norm(), 0.4);
  // At t = 30 s the server answers for the scan of t = 28.05 s (between two sweeps).
  double d2 = 0.0;
  ASSERT_EQ(corrector.apply(28.05, voyage.truth(28.05), Matrix6d::Identity() * 1e-12, &d2), CorrectionVerdict::kApplied);
  const Eigen::Isometry3d corrected = corrector.mapPose(voyage.odometry(now));
  EXPECT_NEAR((corrected.translation() - voyage.truth(now).translation()).norm(), 0.0, 2e-4);  // slerp vs the arc
  EXPECT_NEAR(Eigen::AngleAxisd(corrected.linear().transpose() * voyage.truth(now).linear()).angle(), 0.0, 1e-6);
  EXPECT_GT(d2, 1.0);  // a real disagreement was measured
}

TEST(positioning_map_correction, DisagreementBeyondBothCovariancesIsRefused) {
  MapCorrector corrector;  // defaults: 3 cm + 1 % of the distance since the anchor
  for (int k = 0; k <= 100; ++k) corrector.addOdometry(0.1 * k, pose(0.1 * k, 0.0, 0.0));
  corrector.anchorAt(0.0, pose(0.0, 0.0, 0.0));
  // 10 m since the anchor: sigma 0.13 m per axis. A server pose 1.5 m to the side is refused ...
  const Matrix6d server = Matrix6d::Identity() * 0.05 * 0.05;
  double d2 = 0.0;
  EXPECT_EQ(corrector.apply(10.0, pose(10.0, 1.5, 0.0), server, &d2), CorrectionVerdict::kRefusedDisagrees);
  EXPECT_GT(d2, 22.46);
  EXPECT_NEAR(corrector.mapPose(pose(10.0, 0.0, 0.0)).translation().y(), 0.0, 1e-12);  // nothing changed
  // ... 0.2 m is taken, weighted as a Kalman update: the pose moves by 0.2 m * P / (P + S).
  EXPECT_EQ(corrector.apply(10.0, pose(10.0, 0.2, 0.0), server), CorrectionVerdict::kApplied);
  const double P = 0.13 * 0.13, S = 0.05 * 0.05;
  EXPECT_NEAR(corrector.mapPose(pose(10.0, 0.0, 0.0)).translation().y(), 0.2 * P / (P + S), 1e-9);
}

TEST(positioning_map_correction, HeightAndTiltStayTheBoatsOnlyXYAndYawAreCorrected) {
  MapCorrector corrector;
  for (int k = 0; k <= 500; ++k) corrector.addOdometry(0.1 * k, pose(0.1 * k, 0.0, 0.0));
  // 50 m under a cover: the boat is unsure horizontally (0.53 m) but its height is held by the water (5 cm).
  // The server matched the walls well horizontally (2 cm) but barely sees the height (0.5 m).
  Matrix6d server = Matrix6d::Identity() * 0.02 * 0.02;
  server(2, 2) = 0.5 * 0.5;
  Eigen::Isometry3d matched = pose(50.0, 0.4, 0.0);
  matched.translation().z() += 0.3;
  matched.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix() * matched.linear();
  ASSERT_EQ(corrector.apply(50.0, matched, server), CorrectionVerdict::kApplied);
  // 100 m further on, the height and the tilt of the frame are still the boat's.
  const Eigen::Isometry3d later = corrector.mapPose(pose(150.0, 0.0, 0.0));
  EXPECT_NEAR(later.translation().y(), 0.4 * 0.53 * 0.53 / (0.53 * 0.53 + 0.0004), 1e-6);  // the map's, nearly
  EXPECT_NEAR(later.translation().z(), 1.8, 1e-9);
  EXPECT_NEAR(corrector.T_map_odom().linear()(2, 2), 1.0, 1e-12);
}

TEST(positioning_map_correction, ScanTimesOutsideTheHistoryAreRefused) {
  MapCorrectionConfig config;
  config.history_s = 5.0;
  MapCorrector corrector(config);
  for (int k = 0; k <= 100; ++k) corrector.addOdometry(0.1 * k, pose(0.1 * k, 0.0, 0.0));
  EXPECT_EQ(corrector.apply(2.0, pose(2.0, 0.0, 0.0), Matrix6d::Identity()), CorrectionVerdict::kRefusedOutOfHistory);
  EXPECT_EQ(corrector.apply(11.0, pose(11.0, 0.0, 0.0), Matrix6d::Identity()), CorrectionVerdict::kRefusedOutOfHistory);
  EXPECT_EQ(corrector.apply(8.0, pose(8.0, 0.0, 0.0), Matrix6d::Identity()), CorrectionVerdict::kApplied);
}

TEST(positioning_map_correction, CovarianceGrowsWithDistanceAndResetsAtAnAnchor) {
  MapCorrector corrector;
  for (int k = 0; k <= 200; ++k) corrector.addOdometry(0.1 * k, pose(0.1 * k, 0.0, 0.0));
  corrector.anchorAt(5.0, pose(5.0, 0.0, 0.0));  // at 1 m/s: 5 m travelled at t = 5 s, 20 m at t = 20 s
  EXPECT_NEAR(std::sqrt(corrector.covarianceAt(5.0)(0, 0)), 0.03, 1e-9);
  EXPECT_NEAR(std::sqrt(corrector.covarianceAt(20.0)(0, 0)), 0.03 + 0.01 * 15.0, 1e-9);
  EXPECT_NEAR(std::sqrt(corrector.covarianceAt(20.0)(5, 5)), MapCorrectionConfig{}.anchor_sigma_rad + 0.0002 * 15.0, 1e-9);
  corrector.anchorAt(20.0, pose(20.0, 0.0, 0.0));
  EXPECT_NEAR(std::sqrt(corrector.covarianceAt(20.0)(0, 0)), 0.03, 1e-9);
}

}  // namespace
}  // namespace rivermap::positioning
