// The online seamless estimator on the tiny survey with the drifting odometry.
#include "client/positioning/seamless_estimator.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "tests/positioning/tiny_pass.hpp"

namespace rivermap::positioning {
namespace {

using eval::SectionGroup;
using test::TinyPass;

class positioning_seamless : public ::testing::Test {
 protected:
  const TinyPass& pass = TinyPass::get();
  const OdometryTrajectory odo = test::simulateOdometry(pass.gt_lidar, {});
};

/// Poses from the first initialised frame on.
Trajectory initialisedPart(const SeamlessResult& r) {
  Trajectory out;
  for (std::size_t i = 0; i < r.poses.size(); ++i)
    if (r.log[i].initialized) out.push_back(r.poses[i]);
  return out;
}

TEST_F(positioning_seamless, CentimetresInOpenSkyAndModePerFrame) {
  const SeamlessResult r = runSeamless(odo, pass.observations, pass.extrinsics);
  const Trajectory est = initialisedPart(r);
  ASSERT_GT(est.size(), r.poses.size() - 50);  // initialised within a few seconds
  const auto all = test::ate(est), open = test::ate(est, SectionGroup::kOpenSky),
             shrt = test::ate(est, SectionGroup::kShortCover), lng = test::ate(est, SectionGroup::kLongCover);
  std::printf("seamless ATE RMSE h/v [m]: all %.3f/%.3f open %.3f short %.3f long %.3f (max %.3f)\n",
              all.horizontal_m.rmse, all.vertical_m.rmse, open.horizontal_m.rmse, shrt.horizontal_m.rmse,
              lng.horizontal_m.rmse, lng.horizontal_m.max);
  // Open sky with FIX: frames whose mode is outdoor.
  Trajectory outdoor;
  std::size_t indoor = 0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    if (!r.log[i].initialized) continue;
    if (r.log[i].mode == GnssMode::kOutdoor) outdoor.push_back(r.poses[i]);
    else ++indoor;
  }
  const auto out_ate = test::ate(outdoor, SectionGroup::kOpenSky);
  std::printf("seamless outdoor (FIX) frames in open sky: %zu, h RMSE %.3f m, max %.3f m; indoor frames %zu\n",
              out_ate.horizontal_m.count, out_ate.horizontal_m.rmse, out_ate.horizontal_m.max, indoor);
  EXPECT_LT(out_ate.horizontal_m.rmse, 0.05);
  EXPECT_GT(indoor, 400u);  // the long cover alone is ~60 s without FIX
}

TEST_F(positioning_seamless, WrongFixIsGatedAndOutageStaysBounded) {
  const double t0 = pass.gt_lidar.front().stamp_s;
  std::vector<GnssObservation> obs;
  std::vector<double> wrong, lost;
  for (GnssObservation o : pass.observations) {
    if (o.stamp_s >= t0 + 128.0 && o.stamp_s < t0 + 132.0 && o.isFix()) {
      o.p_map_antenna += Eigen::Vector3d(0.8, 0.6, 0.0);  // 1 m wrong FIX jump
      wrong.push_back(o.stamp_s);
    }
    if (o.stamp_s >= t0 + 20.0 && o.stamp_s < t0 + 50.0) {
      lost.push_back(o.stamp_s);  // 30 s outage in open sky
      continue;
    }
    obs.push_back(o);
  }
  const SeamlessResult r = runSeamless(odo, obs, pass.extrinsics);
  double worst_wrong = 0.0, worst_outage = 0.0;
  for (double t : wrong) worst_wrong = std::max(worst_wrong, test::horizontalErrorAt(r.poses, t));
  for (double t : lost) worst_outage = std::max(worst_outage, test::horizontalErrorAt(r.poses, t));
  int rejected = 0;
  for (const auto& l : r.log) rejected += l.gnss_rejected;
  std::printf("seamless: worst error during a 1 m wrong FIX %.3f m (%d epochs gated), during a 30 s outage %.3f m\n",
              worst_wrong, rejected, worst_outage);
  // Every wrong epoch is gated, so the estimate dead-reckons 4 s (10 m) on an odometry 1 % long and
  // turning 0.05 deg/m: ~0.2 m. The filter has no scale-bias state (the offline adjustment has, < 2 cm).
  EXPECT_LT(worst_wrong, 0.25);
  EXPECT_GE(rejected, 19);
  EXPECT_LT(worst_outage, 1.0);
}

}  // namespace
}  // namespace rivermap::positioning
