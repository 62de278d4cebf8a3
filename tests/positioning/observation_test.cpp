// GNSS fixes to map-frame antenna observations: positions against the antenna truth, GST vs default sigmas,
// the ellipsoidal height, skipped fixes and the mode of each kind.
#include "client/positioning/gnss_observation.hpp"

#include <gtest/gtest.h>

#include "tests/positioning/tiny_pass.hpp"

namespace rivermap::positioning {
namespace {

using nmea::SolutionKind;
using test::TinyPass;

TEST(positioning_observation, FixPositionsMatchTheAntennaTruth) {
  const TinyPass& pass = TinyPass::get();
  std::size_t fixes = 0;
  for (const GnssObservation& o : pass.observations) {
    if (!o.isFix()) continue;
    for (const StampedPose& truth : pass.gt_antenna) {
      if (std::abs(truth.stamp_s - o.stamp_s) > 1e-3) continue;
      const Eigen::Vector3d e = o.p_map_antenna - truth.T_map_frame.translation();
      EXPECT_LT(e.head<2>().norm(), 0.15) << o.stamp_s;
      EXPECT_LT(std::abs(e.z()), 0.4) << o.stamp_s;  // ellipsoidal height: GGA altitude + geoid separation
      ++fixes;
    }
    EXPECT_NEAR(o.sigma_horizontal_m, 0.021, 1e-3);  // from GST, not the 0.03 default
    EXPECT_NEAR(o.sigma_vertical_m, 0.07, 1e-3);
  }
  EXPECT_GT(fixes, 300u);
}

TEST(positioning_observation, DefaultSigmasPerKindWithoutGstAndSkippedFixes) {
  const geo::MapProjection projection(TinyPass::get().projection);
  nmea::GnssFix fix;
  fix.stamp_s = 100.0;
  fix.latitude_deg = 35.6840;
  fix.longitude_deg = 139.7740;
  fix.altitude_msl_m = 1.3;
  fix.geoid_separation_m = 36.7;
  std::vector<nmea::GnssFix> fixes;
  for (SolutionKind k : {SolutionKind::kRtkFixed, SolutionKind::kRtkFloat, SolutionKind::kDgps, SolutionKind::kSingle,
                         SolutionKind::kNone, SolutionKind::kDeadReckoning}) {
    fix.kind = k;
    fixes.push_back(fix);
  }
  fixes.push_back(fixes.front());
  fixes.back().stamp_s = nmea::GnssFix::kNaN;  // no date yet: no stamp, no observation
  const std::vector<GnssObservation> obs = toObservations(fixes, projection);
  ASSERT_EQ(obs.size(), 4u);
  const double expected[4][2] = {{0.03, 0.07}, {0.3, 0.5}, {0.8, 1.5}, {2.0, 4.0}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(obs[i].sigma_horizontal_m, expected[i][0]);
    EXPECT_DOUBLE_EQ(obs[i].sigma_vertical_m, expected[i][1]);
    // The origin's latitude/longitude, h = 1.3 + 36.7 = 38.0 = the origin's height: map (0, 0, 0).
    EXPECT_LT(obs[i].p_map_antenna.norm(), 1e-6);
  }
  EXPECT_EQ(modeOf(obs[0].kind), GnssMode::kOutdoor);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_EQ(modeOf(obs[i].kind), GnssMode::kIndoor);
}

}  // namespace
}  // namespace rivermap::positioning
