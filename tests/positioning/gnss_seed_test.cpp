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

// On board only the epochs received so far are there: past the newest, the last two give the position at
// their velocity, up to max_extrapolation_s; never farther, never across a gap or from a FIX and a FLOAT.
TEST(positioning_gnss_seed, PastTheNewestEpochTheLastTwoExtrapolate) {
  const std::vector<GnssObservation> obs = {epoch(0.0, 0.0, SolutionKind::kRtkFixed, 0.02),
                                            epoch(0.2, 0.5, SolutionKind::kRtkFixed, 0.02)};
  const Extrinsics extrinsics;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(lidarPositionFromFix(obs, 0.3, I, extrinsics).has_value());  // offline: no epoch after it
  SeedSettings on_board;
  on_board.max_extrapolation_s = 0.25;
  const auto ahead = lidarPositionFromFix(obs, 0.3, I, extrinsics, on_board);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(ahead->x(), 0.75, 1e-9);  // 2.5 m/s for 0.1 s more
  EXPECT_NEAR(lidarPositionFromFix(obs, 0.1, I, extrinsics, on_board)->x(), 0.25, 1e-9);  // between: interpolated
  EXPECT_FALSE(lidarPositionFromFix(obs, 0.5, I, extrinsics, on_board).has_value());       // 0.3 s past the newest
  std::vector<GnssObservation> mixed = obs;
  mixed.back().kind = SolutionKind::kRtkFloat;
  EXPECT_FALSE(lidarPositionFromFix(mixed, 0.3, I, extrinsics, on_board).has_value());
  EXPECT_TRUE(lidarPositionFromFloat(mixed, 0.3, I, extrinsics, on_board).has_value());
}

}  // namespace
}  // namespace rivermap::positioning
