// The LiDAR position from the GNSS epochs around a sweep: FIX pairs seed, FLOAT (or FLOAT with FIX) pairs
// only bound the odometry, anything else or a gap gives nothing; the lever arm turns with the LiDAR.
#include <gtest/gtest.h>

#include <cmath>

#include "client/positioning/gnss_seed.hpp"

namespace rivermap::positioning {
namespace {

using nmea::SolutionKind;

GnssObservation epoch(double t, double x, SolutionKind kind, double sigma_m) {
  return {t, Eigen::Vector3d(x, 0.0, 3.0), sigma_m, 2.0 * sigma_m, kind, 2.0};
}

TEST(positioning_gnss_seed, FixPairsSeedFloatPairsBoundAndGapsGiveNothing) {
  const std::vector<GnssObservation> obs = {
      epoch(0.0, 0.0, SolutionKind::kRtkFixed, 0.02), epoch(0.2, 0.5, SolutionKind::kRtkFixed, 0.02),
      epoch(0.4, 1.0, SolutionKind::kRtkFloat, 0.30), epoch(0.6, 1.5, SolutionKind::kRtkFloat, 0.25),
      epoch(0.8, 2.0, SolutionKind::kDgps, 0.80),     epoch(2.0, 5.0, SolutionKind::kRtkFloat, 0.30),
  };
  Extrinsics extrinsics;  // antenna 1 m ahead of the LiDAR
  extrinsics.T_body_antenna.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  const Eigen::Matrix3d facing_y = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  const auto fix = lidarPositionFromFix(obs, 0.1, facing_y, extrinsics);
  ASSERT_TRUE(fix.has_value());
  EXPECT_NEAR(fix->x(), 0.25, 1e-9);   // halfway between the epochs
  EXPECT_NEAR(fix->y(), -1.0, 1e-9);   // the antenna is 1 m ahead along +y
  EXPECT_FALSE(lidarPositionFromFloat(obs, 0.1, facing_y, extrinsics).has_value());  // FIX pair: a seed

  EXPECT_FALSE(lidarPositionFromFix(obs, 0.3, facing_y, extrinsics).has_value());    // FIX + FLOAT
  const auto mixed = lidarPositionFromFloat(obs, 0.3, facing_y, extrinsics);
  ASSERT_TRUE(mixed.has_value());
  EXPECT_NEAR(mixed->p_map_lidar.x(), 0.75, 1e-9);
  EXPECT_DOUBLE_EQ(mixed->sigma_horizontal_m, 0.30);  // the larger sigma
  const auto floating = lidarPositionFromFloat(obs, 0.5, facing_y, extrinsics);
  ASSERT_TRUE(floating.has_value());
  EXPECT_DOUBLE_EQ(floating->sigma_horizontal_m, 0.30);

  EXPECT_FALSE(lidarPositionFromFloat(obs, 0.7, facing_y, extrinsics).has_value());  // FLOAT + DGPS
  EXPECT_FALSE(lidarPositionFromFloat(obs, 1.5, facing_y, extrinsics).has_value());  // 1.2 s gap
  EXPECT_FALSE(lidarPositionFromFloat(obs, -0.1, facing_y, extrinsics).has_value()); // before the log
  EXPECT_FALSE(lidarPositionFromFloat(obs, 2.5, facing_y, extrinsics).has_value());  // after it
}

}  // namespace
}  // namespace rivermap::positioning
