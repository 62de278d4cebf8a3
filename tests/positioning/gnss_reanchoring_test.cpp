// Re-anchoring the odom frame when FIX returns after a cover: the odometry drifted by a rigid error (3 m and
// 0.8 deg, like the demo's expressway); the first FIX moves the frame in x and y, the settled FIX track gives
// the yaw, and sweeps in between are neither pulled nor lost. The start settles the same way. Short gaps,
// short or slow tracks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "client/positioning/gnss_reanchoring.hpp"
#include "client/positioning/pose_track.hpp"

namespace rivermap::positioning {
namespace {

Eigen::Isometry3d rigid(double x, double y, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << x, y, 0.0;
  return T;
}

// The boat leaves a cover at 2.5 m/s on a gentle arc, 10 Hz sweeps, FIX noise 2 cm.
struct Exit {
  Eigen::Isometry3d T_map_odom_true = rigid(3.1, -1.4, 0.014);  // what the drift did to the odom frame
  std::mt19937 rng{7};
  std::normal_distribution<double> noise{0.0, 0.02};
  Eigen::Vector3d mapAt(double t) const {
    const double s = 2.5 * t, radius = 400.0;
    return {radius * std::sin(s / radius), radius * (1.0 - std::cos(s / radius)), 1.8};
  }
  Eigen::Vector3d odomAt(double t) const { return T_map_odom_true.inverse() * mapAt(t); }
  Eigen::Vector3d fixAt(double t) { return mapAt(t) + Eigen::Vector3d(noise(rng), noise(rng), 0.0); }
};

TEST(positioning_reanchoring, FirstFixMovesTheFrameThenTheSettledTrackGivesTheYaw) {
  Exit exit;
  GnssReanchoring r;
  r.start(0.0, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.use(0.1), FixUse::kSettle);     // the start settles like a gap's end
  EXPECT_EQ(r.use(5.0), FixUse::kReanchor);  // FIX back after 4.9 s
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T = r.reanchor(5.0, exit.fixAt(5.0), exit.odomAt(5.0), T);
  // x and y land on the FIX there; the yaw is still the odometry's.
  EXPECT_LT(((T * exit.odomAt(5.0)) - exit.mapAt(5.0)).head<2>().norm(), 0.05);
  EXPECT_DOUBLE_EQ(yawOf(T.linear()), 0.0);
  int settling = 0;
  std::optional<Eigen::Isometry3d> fitted;
  for (double t = 5.1; t < 20.0 && !fitted; t += 0.1) {
    ASSERT_EQ(r.use(t), FixUse::kSettle);
    ++settling;
    fitted = r.settle(t, exit.fixAt(t), exit.odomAt(t), T);
  }
  ASSERT_TRUE(fitted.has_value());
  // 8 m of FIX track at 2.5 m/s (noise lengthens it a little): about 32 sweeps.
  EXPECT_GE(settling, 25);
  EXPECT_LE(settling, 33);
  EXPECT_NEAR(yawOf(fitted->linear()), 0.014, 0.004);  // 0.23 deg from an 8 m track with 2 cm noise
  EXPECT_LT(((*fitted * exit.odomAt(20.0)) - exit.mapAt(20.0)).head<2>().norm(), 0.05);
  EXPECT_EQ(r.use(9.0), FixUse::kSeed);
}

TEST(positioning_reanchoring, AFixRunEndingWhileSettlingIsFittedIfLongEnough) {
  Exit exit;
  GnssReanchoring r;
  r.start(0.0, Eigen::Vector3d::Zero());
  Eigen::Isometry3d T = r.reanchor(5.0, exit.fixAt(5.0), exit.odomAt(5.0), Eigen::Isometry3d::Identity());
  for (double t = 5.1; t < 7.55; t += 0.1) ASSERT_FALSE(r.settle(t, exit.fixAt(t), exit.odomAt(t), T));  // 6.2 m
  const auto fitted = r.withoutFix(T);  // the next sweep has no FIX (a short cover)
  ASSERT_TRUE(fitted.has_value());
  EXPECT_NEAR(yawOf(fitted->linear()), 0.014, 0.005);
  EXPECT_FALSE(r.withoutFix(*fitted).has_value());  // once
}

TEST(positioning_reanchoring, ATrackTooShortForAYawKeepsTheTranslation) {
  Exit exit;
  GnssReanchoring r;
  r.start(0.0, Eigen::Vector3d::Zero());
  const Eigen::Isometry3d T = r.reanchor(5.0, exit.fixAt(5.0), exit.odomAt(5.0), Eigen::Isometry3d::Identity());
  for (double t = 5.1; t < 6.05; t += 0.1) ASSERT_FALSE(r.settle(t, exit.fixAt(t), exit.odomAt(t), T));  // 2.5 m
  EXPECT_FALSE(r.withoutFix(T).has_value());
  // A boat holding station after the gap: the time cap ends the settling without a yaw.
  GnssReanchoring still;
  still.start(0.0, Eigen::Vector3d::Zero());
  const Eigen::Isometry3d T2 = still.reanchor(5.0, exit.mapAt(5.0), exit.odomAt(5.0), Eigen::Isometry3d::Identity());
  std::optional<Eigen::Isometry3d> fitted;
  double t = 5.1;
  for (; t < 12.0 && still.use(t) == FixUse::kSettle; t += 0.1) fitted = still.settle(t, exit.mapAt(5.0), exit.odomAt(5.0), T2);
  EXPECT_FALSE(fitted.has_value());
  EXPECT_LT(t, 11.2);  // ended by max_settle_s
  EXPECT_EQ(still.use(t), FixUse::kSeed);
}

// The start pose's heading comes from the first FIX epochs' baseline, a few tenths of a degree off (here 0.5
// deg): the first 8 m of track settle and fit it, as after a gap, without moving the start in x and y.
TEST(positioning_reanchoring, TheStartSettlesAndTheFitGivesItsHeading) {
  Exit start;
  start.T_map_odom_true = rigid(0.0, 0.0, 0.0087);
  GnssReanchoring r;
  r.start(0.0, start.odomAt(0.0));
  std::optional<Eigen::Isometry3d> fitted;
  int settling = 0;
  for (double t = 0.1; t < 10.0 && !fitted; t += 0.1) {
    ASSERT_EQ(r.use(t), FixUse::kSettle);
    ++settling;
    fitted = r.settle(t, start.fixAt(t), start.odomAt(t), Eigen::Isometry3d::Identity());
  }
  ASSERT_TRUE(fitted.has_value());
  EXPECT_GE(settling, 25);
  EXPECT_LE(settling, 33);
  EXPECT_NEAR(yawOf(fitted->linear()), 0.0087, 0.004);
  EXPECT_LT(((*fitted * start.odomAt(0.0)) - start.mapAt(0.0)).head<2>().norm(), 0.05);
  EXPECT_EQ(r.use(3.5), FixUse::kSeed);
}

// A start whose baseline heading is 3 deg off (a short baseline, or a boat crabbing in a current): from 2 m of
// track on, refined() reports the boat's frame better than the start's, long before the track settles; it
// changes nothing the odometry is seeded with.
TEST(positioning_reanchoring, WhileSettlingTheTrackSoFarPlacesTheBoat) {
  Exit start;
  start.T_map_odom_true = rigid(0.0, 0.0, 0.052);
  GnssReanchoring r;
  r.start(0.0, start.odomAt(0.0));
  const Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double first_refined_s = -1.0, worst_refined_m = 0.0, worst_unrefined_m = 0.0;
  for (double t = 0.1; t < 10.0 && r.use(t) == FixUse::kSettle; t += 0.1) {
    const auto settled = r.settle(t, start.fixAt(t), start.odomAt(t), T);
    if (settled) break;
    const auto refined = r.refined(T);
    if (!refined) {
      EXPECT_LT(t, 1.0);
      continue;
    }
    if (first_refined_s < 0.0) first_refined_s = t;
    worst_refined_m = std::max(worst_refined_m, ((*refined * start.odomAt(t)) - start.mapAt(t)).head<2>().norm());
    worst_unrefined_m = std::max(worst_unrefined_m, ((T * start.odomAt(t)) - start.mapAt(t)).head<2>().norm());
  }
  EXPECT_NEAR(first_refined_s, 0.8, 0.25);     // 2 m at 2.5 m/s
  EXPECT_GT(worst_unrefined_m, 0.35);          // 3 deg over 8 m
  EXPECT_LT(worst_refined_m, 0.05);
  EXPECT_FALSE(r.refined(T).has_value());      // settled: the fit is T_map_odom itself now
}

TEST(positioning_reanchoring, ShortGapsKeepSeeding) {
  GnssReanchoring r;
  r.start(0.0, Eigen::Vector3d::Zero());
  // Settle the start on a straight 8 m track first.
  std::optional<Eigen::Isometry3d> fitted;
  for (int i = 1; i <= 40 && !fitted; ++i) {
    const Eigen::Vector3d p(0.25 * i, 0.0, 0.0);
    fitted = r.settle(0.1 * i, p, p, Eigen::Isometry3d::Identity());
  }
  ASSERT_TRUE(fitted.has_value());
  for (int i = 33; i <= 60; ++i) {  // seeding up to 6.0 s
    ASSERT_EQ(r.use(0.1 * i), FixUse::kSeed);
    r.seeded(0.1 * i, Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(r.use(6.9), FixUse::kSeed);       // 0.9 s without FIX
  EXPECT_EQ(r.use(7.05), FixUse::kReanchor);  // 1.05 s
}

}  // namespace
}  // namespace rivermap::positioning
