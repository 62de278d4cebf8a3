// The offline trajectory on the tiny survey with an odometry drifting 1 % in scale and 0.05 deg/m in yaw:
// the paper's short-cover interpolation (12 m bridge) and traverse (115 m expressway), the least-squares
// adjustment beside them, a wrong-FIX jump, a slipped match, a 30 s outage in open sky, and 7000 frames.
#include "client/positioning/offline_trajectory.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <random>

#include "client/positioning/least_squares_adjustment.hpp"
#include "client/positioning/match_edge_covariance.hpp"
#include "tests/positioning/tiny_pass.hpp"

namespace rivermap::positioning {
namespace {

using eval::SectionGroup;
using test::hRmse;
using test::TinyPass;

void report(const char* name, const Trajectory& est) {
  const auto all = test::ate(est), open = test::ate(est, SectionGroup::kOpenSky),
             shrt = test::ate(est, SectionGroup::kShortCover), lng = test::ate(est, SectionGroup::kLongCover);
  std::printf("%-22s ATE RMSE h/v [m]: all %.3f/%.3f open %.3f short %.3f long %.3f (max %.3f)\n", name,
              all.horizontal_m.rmse, all.vertical_m.rmse, open.horizontal_m.rmse, shrt.horizontal_m.rmse,
              lng.horizontal_m.rmse, lng.horizontal_m.max);
}

/// The least-squares adjustment is gated against the paper's method with this margin per section: in the long
/// cover the traverse's two-azimuth rule fits this odometry's linear yaw drift exactly, and the adjustment
/// (random-walk weights plus one pass-wide scale and yaw-rate bias) comes within a few centimetres of it.
constexpr double kLsqMargin_m = 0.04;

/// The weights that match simulateOdometry's errors: a linear yaw drift with accurate translation. The
/// defaults are set for the real scan matching (loose translation, tight yaw) and are measured on tiny and
/// demo passes by the regression tests instead.
LeastSquaresSettings simulatedOdometryWeights() {
  LeastSquaresSettings s;
  s.odometry_sigma_per_m = 0.01;
  s.vertical_sigma_per_m = 0.01;
  s.yaw_sigma_per_m = 0.002;
  s.float_sigma_scale = 2.0;
  s.yaw_bias_sigma_rad_per_m = 0.005;  // simulateOdometry's yaw drift is one rate over the whole pass
  return s;
}

class positioning_offline : public ::testing::Test {
 protected:
  const TinyPass& pass = TinyPass::get();
  const OdometryTrajectory odo = test::simulateOdometry(pass.gt_lidar, {});
};

// Under the 12 m bridge the FIX gap is 11.8 s / 30 m (FLOAT before and after the deck), and the true track
// leaves the constant-speed chord by up to 1.05 m there (lateral wander): the paper's interpolation cannot
// reach 10 cm on that gap, and the measured figure is gated as it is. The paper method with the straightness
// check (odometry vs chord) traverses it instead and reaches the 10 cm.
TEST_F(positioning_offline, ShortCoverInterpolationUnderTheBridge) {
  const OfflineResult r = interpolateShortCovers(odo, pass.observations, pass.extrinsics);
  report("interpolation", r.poses);
  EXPECT_LT(hRmse(r.poses, SectionGroup::kShortCover), 0.60);
  const OfflineResult paper = paperOfflineTrajectory(odo, pass.observations, pass.extrinsics);
  EXPECT_LT(hRmse(paper.poses, SectionGroup::kShortCover), 0.10);
  EXPECT_LT(test::ate(paper.poses, SectionGroup::kShortCover).horizontal_m.max, 0.15);
}

// On a truly straight, constant-speed gap the interpolation is exact up to the FIX noise.
TEST(positioning_offline_synthetic, InterpolationIsExactOnAStraightConstantSpeedGap) {
  Trajectory gt;
  std::vector<GnssObservation> obs;
  const Extrinsics ex;  // antenna at the LiDAR
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.1 * i;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotZ(0.3);
    T.translation() = Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0.0) * 2.5 * t;
    gt.push_back({t, T});
    const bool covered = t > 5.0 && t < 15.0;  // a 25 m gap
    if (i % 2 == 0 && !covered)
      obs.push_back({t, T.translation(), 0.02, 0.05, nmea::SolutionKind::kRtkFixed, 2.5});
  }
  const OfflineResult r = interpolateShortCovers(test::simulateOdometry(gt, {}), obs, ex);
  double worst = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i)
    worst = std::max(worst, (r.poses[i].T_map_frame.translation() - gt[i].T_map_frame.translation()).norm());
  EXPECT_LT(worst, 1e-6);
}

TEST_F(positioning_offline, TraverseOverTheLongCover) {
  const OfflineResult r = openTraverse(odo, pass.observations, pass.extrinsics);
  report("traverse", r.poses);
  EXPECT_LT(hRmse(r.poses, SectionGroup::kLongCover), 0.20);
  EXPECT_LT(test::ate(r.poses, SectionGroup::kLongCover).vertical_m.rmse, 0.10);
  // Linear interpolation across the 150 m curved gap is the wrong tool there.
  const OfflineResult lin = interpolateShortCovers(odo, pass.observations, pass.extrinsics);
  EXPECT_GT(hRmse(lin.poses, SectionGroup::kLongCover), hRmse(r.poses, SectionGroup::kLongCover));
}

TEST_F(positioning_offline, PaperMethodAndLeastSquares) {
  const OfflineResult paper = paperOfflineTrajectory(odo, pass.observations, pass.extrinsics);
  report("paper (interp+trav)", paper.poses);
  const auto t0 = std::chrono::steady_clock::now();
  const LeastSquaresResult lsq = adjustLeastSquares(odo, pass.observations, pass.extrinsics, simulatedOdometryWeights());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report("least squares", lsq.poses);
  std::printf("least squares: %zu nodes, %zu GNSS, %d iterations, cost %.1f -> %.1f, %.3f s\n", lsq.nodes,
              lsq.gnss_used, lsq.iterations, lsq.initial_cost, lsq.final_cost, seconds);
  EXPECT_LT(hRmse(paper.poses), 0.06);
  EXPECT_LT(hRmse(paper.poses, SectionGroup::kShortCover), 0.10);
  EXPECT_LT(hRmse(paper.poses, SectionGroup::kLongCover), 0.20);
  for (SectionGroup g : {SectionGroup::kAll, SectionGroup::kShortCover, SectionGroup::kLongCover})
    EXPECT_LE(hRmse(lsq.poses, g), hRmse(paper.poses, g) + kLsqMargin_m) << toString(g);
  EXPECT_LT(test::ate(lsq.poses).vertical_m.rmse, 0.10);
}

/// The observations with a 1 m wrong-FIX jump (0.8 east, 0.6 north) on the FIX epochs in [from, to) s.
std::vector<GnssObservation> withWrongFix(std::vector<GnssObservation> obs, double from_s, double to_s,
                                          std::vector<std::size_t>& changed) {
  for (std::size_t i = 0; i < obs.size(); ++i)
    if (obs[i].isFix() && obs[i].stamp_s >= from_s && obs[i].stamp_s < to_s) {
      obs[i].p_map_antenna += Eigen::Vector3d(0.8, 0.6, 0.0);
      changed.push_back(i);
    }
  return obs;
}

double worstErrorAt(const Trajectory& est, const std::vector<GnssObservation>& obs, const std::vector<std::size_t>& at) {
  double worst = 0.0;
  for (std::size_t i : at) worst = std::max(worst, test::horizontalErrorAt(est, obs[i].stamp_s));
  return worst;
}

TEST_F(positioning_offline, WrongFixJumpIsRejectedNotFollowed) {
  const double t0 = pass.gt_lidar.front().stamp_s;
  std::vector<std::size_t> changed;
  const auto obs = withWrongFix(pass.observations, t0 + 40.0, t0 + 44.0, changed);
  ASSERT_GE(changed.size(), 19u);
  const std::vector<bool> flags = rejectWrongFix(odo, obs, pass.extrinsics);
  std::size_t caught = 0, false_alarms = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const bool was_changed = std::find(changed.begin(), changed.end(), i) != changed.end();
    caught += was_changed && flags[i];
    false_alarms += !was_changed && flags[i];
  }
  const OfflineResult paper = paperOfflineTrajectory(odo, obs, pass.extrinsics);
  const LeastSquaresResult lsq = adjustLeastSquares(odo, obs, pass.extrinsics, simulatedOdometryWeights());
  LeastSquaresSettings no_flags = simulatedOdometryWeights();
  no_flags.exclude_rejected_fix = false;  // the robust loss alone
  const LeastSquaresResult robust_only = adjustLeastSquares(odo, obs, pass.extrinsics, no_flags);
  std::printf("wrong FIX: %zu of %zu caught, %zu false alarms; worst error at those epochs: paper %.3f, "
              "least squares %.3f, robust loss only %.3f m\n", caught, changed.size(), false_alarms,
              worstErrorAt(paper.poses, obs, changed), worstErrorAt(lsq.poses, obs, changed),
              worstErrorAt(robust_only.poses, obs, changed));
  EXPECT_EQ(caught, changed.size());
  EXPECT_LE(false_alarms, 5u);
  EXPECT_LT(worstErrorAt(paper.poses, obs, changed), 0.10);
  EXPECT_LT(worstErrorAt(lsq.poses, obs, changed), 0.10);
  EXPECT_LT(worstErrorAt(robust_only.poses, obs, changed), 0.10);
}

TEST_F(positioning_offline, ThirtySecondOutageInOpenSky) {
  const double t0 = pass.gt_lidar.front().stamp_s;
  std::vector<GnssObservation> obs;
  std::vector<std::size_t> lost;
  for (const GnssObservation& o : pass.observations) {
    if (o.stamp_s >= t0 + 20.0 && o.stamp_s < t0 + 50.0) {
      lost.push_back(obs.size());
      obs.push_back(o);  // kept only to name the epochs below
      obs.back().kind = nmea::SolutionKind::kNone;
      continue;
    }
    obs.push_back(o);
  }
  const OfflineResult paper = paperOfflineTrajectory(odo, obs, pass.extrinsics);
  // The simulated odometry drifts 0.05 deg/m in yaw over the whole pass, which the defaults (the real scan
  // matching's, no pass-wide yaw drift) do not model: with them the worst error here is 0.32 m.
  const LeastSquaresResult lsq = adjustLeastSquares(odo, obs, pass.extrinsics, simulatedOdometryWeights());
  const double paper_worst = worstErrorAt(paper.poses, obs, lost), lsq_worst = worstErrorAt(lsq.poses, obs, lost);
  std::printf("30 s outage (open sky, with the stop and 15 deg turn): worst error paper %.3f, least squares %.3f m\n",
              paper_worst, lsq_worst);
  EXPECT_LT(paper_worst, 0.20);
  EXPECT_LT(lsq_worst, 0.20);
}

/// The odometry with one slipped match at `at_s`: that sweep turned `yaw_rad` more than the boat did, and every
/// later pose with it (about the slipped sweep), as a match that fell into a wrong minimum does.
OdometryTrajectory withSlip(OdometryTrajectory odo, double at_s, double yaw_rad) {
  std::size_t k = 0;
  while (k + 1 < odo.size() && odo[k].stamp_s < at_s) ++k;
  const Eigen::Isometry3d pivot = odo[k].T_odom_lidar;
  Eigen::Isometry3d turn = Eigen::Isometry3d::Identity();
  turn.linear() = rotZ(yaw_rad);
  const Eigen::Isometry3d about_pivot = Eigen::Translation3d(pivot.translation()) * turn *
                                        Eigen::Translation3d(-pivot.translation());
  for (std::size_t i = k + 1; i < odo.size(); ++i) odo[i].T_odom_lidar = about_pivot * odo[i].T_odom_lidar;
  return odo;
}

// One sweep that turned 12 deg in open sky (canal, easy world 2, at 201 s: the adjustment then bent the
// following 870 m cover by up to 19.8 m). The FIX run around it is right all along, so the wrong-FIX
// rejection must not judge it wrong because the odometry jumped, and the adjustment must let the slip go.
TEST_F(positioning_offline, OneSlippedMatchIsLetGoAndTheFixAfterItBelieved) {
  const double t0 = pass.gt_lidar.front().stamp_s, slip_s = t0 + 30.0;
  const OdometryTrajectory slipped = withSlip(odo, slip_s, 12.0 * test::kDeg);
  const LeastSquaresResult clean = adjustLeastSquares(odo, pass.observations, pass.extrinsics, simulatedOdometryWeights());
  const LeastSquaresResult lsq = adjustLeastSquares(slipped, pass.observations, pass.extrinsics, simulatedOdometryWeights());
  std::size_t rejected = 0;
  for (bool r : lsq.rejected_fix) rejected += r;
  double worst_m = 0.0;
  for (const GnssObservation& o : pass.observations)
    if (o.isFix() && o.stamp_s > slip_s - 5.0 && o.stamp_s < slip_s + 30.0)
      worst_m = std::max(worst_m, test::horizontalErrorAt(lsq.poses, o.stamp_s));
  std::printf("slipped match (12 deg at +30 s): %zu slips found, %zu FIX judged wrong, worst error around it %.3f m, "
              "overall %.3f m (without the slip %.3f m)\n", lsq.slips_s.size(), rejected, worst_m, hRmse(lsq.poses),
              hRmse(clean.poses));
  ASSERT_EQ(lsq.slips_s.size(), 1u);
  EXPECT_NEAR(lsq.slips_s.front(), slip_s, 0.15);
  EXPECT_LE(rejected, 5u);
  EXPECT_LT(worst_m, 0.10);
  EXPECT_LT(hRmse(lsq.poses), hRmse(clean.poses) + 0.01);
}

/// The truth's increments with white noise, and along the sensor's x `along_sigma_m(stamp)` more: a bank
/// the scans cannot see along, where the odometry held the motion model's guess.
OdometryTrajectory odometryWeakAlong(const Trajectory& gt, const std::function<double(double)>& along_sigma_m) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  OdometryTrajectory odo{{gt.front().stamp_s, gt.front().T_map_frame}};
  for (std::size_t i = 1; i < gt.size(); ++i) {
    Eigen::Isometry3d step = gt[i - 1].T_map_frame.inverse() * gt[i].T_map_frame;
    step.translation() += 0.0005 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    step.translation().x() += along_sigma_m(gt[i].stamp_s) * n01(rng);
    odo.push_back({gt[i].stamp_s, odo.back().T_odom_lidar * step});
  }
  return odo;
}

// Under tiny's 115 m cover the middle third is a bare bank: the odometry there held its guess along the
// track (3 cm per sweep of error), elsewhere the scans saw everything (0.5 mm). The hand-set sigmas spread
// the along-track misclosure over the whole cover; with the matches' sigmas it goes where they were blind.
TEST_F(positioning_offline, TheMatchesSigmasPutTheMisclosureWhereTheScansWereBlind) {
  double cover_begin_s = 0.0, cover_end_s = 0.0;
  for (const SectionLabel& l : pass.labels)
    if (l.cover == CoverKind::kLongCover) {
      if (cover_begin_s == 0.0) cover_begin_s = l.stamp_s;
      cover_end_s = l.stamp_s;
    }
  ASSERT_GT(cover_end_s - cover_begin_s, 20.0);
  const double third_s = (cover_end_s - cover_begin_s) / 3.0;
  auto blind = [&](double t) { return t > cover_begin_s + third_s && t < cover_end_s - third_s; };
  const OdometryTrajectory odometry = odometryWeakAlong(pass.gt_lidar, [&](double t) { return blind(t) ? 0.03 : 0.0; });
  std::vector<SweepMatchSigmas> sweeps;
  for (const OdometryFrame& f : odometry)
    sweeps.push_back({true, {blind(f.stamp_s) ? 0.03 : 0.0005, 0.0005, 0.0005, 1e-4, 1e-4, 1e-5}});
  LeastSquaresSettings with_matches;
  with_matches.edge_covariance = matchEdgeCovariance(sweeps, 1.0);
  const LeastSquaresResult hand = adjustLeastSquares(odometry, pass.observations, pass.extrinsics);
  const LeastSquaresResult matched = adjustLeastSquares(odometry, pass.observations, pass.extrinsics, with_matches);
  report("hand-set sigmas", hand.poses);
  report("with the matches'", matched.poses);
  // Measured 0.097 against 0.137 m; the blind third's own random walk (3 cm per sweep over 150 sweeps) is
  // the floor that no weighting removes.
  EXPECT_LT(hRmse(matched.poses, SectionGroup::kLongCover), 0.8 * hRmse(hand.poses, SectionGroup::kLongCover));
  EXPECT_LE(hRmse(matched.poses, SectionGroup::kOpenSky), hRmse(hand.poses, SectionGroup::kOpenSky) + 0.002);
}

TEST(positioning_offline_synthetic, LeastSquaresOnSevenThousandFrames) {
  // A 700 s pass at 2.5 m/s on a gentle S-curve, FIX every 0.2 s except a 60 s cover.
  Trajectory gt;
  std::vector<GnssObservation> obs;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  for (int i = 0; i < 7000; ++i) {
    const double t = 0.1 * i;
    yaw += 0.1 * 0.004 * std::sin(t / 60.0);
    p += 0.25 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotZ(yaw);
    T.translation() = p;
    gt.push_back({t, T});
    if (i % 2 == 0 && !(t > 300.0 && t < 360.0))
      obs.push_back({t, p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), 0.02, 0.05,
                     nmea::SolutionKind::kRtkFixed, 2.5});
  }
  const OdometryTrajectory odo = test::simulateOdometry(gt, {});
  const auto t_start = std::chrono::steady_clock::now();
  const LeastSquaresResult lsq = adjustLeastSquares(odo, obs, Extrinsics{}, simulatedOdometryWeights());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  double sum2 = 0.0;
  for (std::size_t i = 0; i < gt.size(); ++i)
    sum2 += (lsq.poses[i].T_map_frame.translation() - gt[i].T_map_frame.translation()).head<2>().squaredNorm();
  // The time is printed, not gated: speed is bench_odometry's to measure.
  std::printf("least squares, 7000 frames: %.3f s, %d iterations, h RMSE %.3f m, scale bias %.4f, yaw bias %.2e rad/m\n",
              seconds, lsq.iterations, std::sqrt(sum2 / static_cast<double>(gt.size())), lsq.scale_bias,
              lsq.yaw_bias_rad_per_m);
  EXPECT_LT(lsq.iterations, simulatedOdometryWeights().max_iterations);  // converged before the cap
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(gt.size())), 0.05);
}

}  // namespace
}  // namespace rivermap::positioning
