// The online seamless estimator fed an odometry shaped like the pipeline's: it starts after the GNSS log
// (the pipeline starts at the first FIX baseline, so the first GNSS epochs precede the first sweep) and is
// already in the map frame (odom-to-map yaw ~0). Regression for a divergence to 1e5 m: the epochs before the
// first frame were all paired with the first frame's odometry pose, so the odometry baseline was zero and
// the initial yaw became the GNSS course (~-98 deg) instead of ~0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "client/positioning/seamless_estimator.hpp"
#include "tests/positioning/tiny_pass.hpp"

namespace rivermap::positioning {
namespace {

using eval::SectionGroup;
using test::TinyPass;

OdometryTrajectory toOdometry(const Trajectory& t) {
  OdometryTrajectory out;
  for (const auto& p : t) out.push_back({p.stamp_s, p.T_map_frame});
  return out;
}

Trajectory toTrajectory(const OdometryTrajectory& o) {
  Trajectory out;
  for (const auto& f : o) out.push_back({f.stamp_s, f.T_odom_lidar});
  return out;
}

/// Outdoor (FIX) frames only, and the largest |odom-to-map yaw| over the initialised frames.
struct Split {
  Trajectory outdoor;
  double max_yaw_rad = 0.0;
  double first_yaw_rad = std::nan("");  ///< at the first initialised frame
};

Split split(const SeamlessResult& r, const OdometryTrajectory& odo) {
  Split s;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    if (!r.log[i].initialized) continue;
    if (r.log[i].mode == GnssMode::kOutdoor) s.outdoor.push_back(r.poses[i]);
    const double yaw = wrapAngle(yawOf(r.poses[i].T_map_frame.linear()) - yawOf(odo[i].T_odom_lidar.linear()));
    s.max_yaw_rad = std::max(s.max_yaw_rad, std::abs(yaw));
    if (std::isnan(s.first_yaw_rad)) s.first_yaw_rad = yaw;
  }
  return s;
}

// tests/positioning/data/tiny_survey_pipeline_odometry.tum: rivermap-odometry's result.trajectory on the
// tiny survey (rivermap-sim --scenario tiny --pass survey; rivermap-odometry <pass> -o it.tum), first sweep
// 0.8 s after the first GNSS epoch, horizontal ATE ~0.4 m.
TEST(positioning_seamless_pipeline, RealOdometryStaysBounded) {
  const TinyPass& pass = TinyPass::get();
  const OdometryTrajectory odo =
      toOdometry(io::readTum(RIVERMAP_SOURCE_DIR "/tests/positioning/data/tiny_survey_pipeline_odometry.tum"));
  ASSERT_GT(odo.size(), 1500u);
  ASSERT_GT(odo.front().stamp_s, pass.observations.front().stamp_s);  // the pattern that failed
  const SeamlessResult r = runSeamless(odo, pass.observations, pass.extrinsics);
  const Trajectory odo_t = toTrajectory(odo);
  const Split s = split(r, odo);
  const auto out_open = test::ate(s.outdoor, SectionGroup::kOpenSky);
  std::printf("pipeline odometry h RMSE [m]: all %.3f cover short %.3f long %.3f\n", test::hRmse(odo_t),
              test::hRmse(odo_t, SectionGroup::kShortCover), test::hRmse(odo_t, SectionGroup::kLongCover));
  std::printf("seamless on it    h RMSE [m]: all %.3f cover short %.3f long %.3f; outdoor open sky %.3f "
              "(max %.3f); max |yaw_map_odom| %.2f deg\n",
              test::hRmse(r.poses), test::hRmse(r.poses, SectionGroup::kShortCover),
              test::hRmse(r.poses, SectionGroup::kLongCover), out_open.horizontal_m.rmse, out_open.horizontal_m.max,
              s.max_yaw_rad / test::kDeg);
  ASSERT_TRUE(r.log[50].initialized);          // within 5 s of the first sweep...
  EXPECT_LT(s.max_yaw_rad, 6.0 * test::kDeg);  // ...and not with the GNSS course (-98 deg) as the odom-to-map yaw
  // 0.18 m: the estimate follows the odometry's slips (0.8 m in 1 s at 118 s), beyond its 1 %/m noise model,
  // and gates the FIXes until they fall inside; was 4e5 m.
  EXPECT_LT(out_open.horizontal_m.rmse, 0.25);
  EXPECT_GT(out_open.horizontal_m.count, 800u);
  EXPECT_LT(test::hRmse(r.poses, SectionGroup::kShortCover), 2.0 * test::hRmse(odo_t, SectionGroup::kShortCover));
  EXPECT_LT(test::hRmse(r.poses, SectionGroup::kLongCover), 2.0 * test::hRmse(odo_t, SectionGroup::kLongCover));
  EXPECT_LT(test::hRmse(r.poses), 2.0 * test::hRmse(odo_t));
}

// The same pattern synthesised: the drifting simulated odometry (odom frame turned by 40 deg) starting 1 s
// after the GNSS log.
TEST(positioning_seamless_pipeline, OdometryStartingAfterTheGnssLog) {
  const TinyPass& pass = TinyPass::get();
  OdometryTrajectory odo = test::simulateOdometry(pass.gt_lidar, {});
  odo.erase(odo.begin(), odo.begin() + 10);
  const SeamlessResult r = runSeamless(odo, pass.observations, pass.extrinsics);
  ASSERT_TRUE(r.log[50].initialized);
  const Split s = split(r, odo);
  const auto out_open = test::ate(s.outdoor, SectionGroup::kOpenSky);
  Trajectory initialised;  // before, the output is the odometry, in its own frame
  for (std::size_t i = 0; i < r.poses.size(); ++i)
    if (r.log[i].initialized) initialised.push_back(r.poses[i]);
  std::printf("late-start simulated odometry: seamless h RMSE all %.3f m, outdoor open sky %.3f m\n",
              test::hRmse(initialised), out_open.horizontal_m.rmse);
  EXPECT_LT(std::abs(s.first_yaw_rad + 40.0 * test::kDeg), 2.0 * test::kDeg);  // odom turned by +40 deg
  EXPECT_LT(out_open.horizontal_m.rmse, 0.05);
  EXPECT_LT(test::hRmse(initialised), 3.0);  // the drifting odometry's long cover: 2.5 m in positioning_seamless
}

}  // namespace
}  // namespace rivermap::positioning
