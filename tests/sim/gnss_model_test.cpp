// GNSS receiver model: epoch timing, no solution under decks (checked against the deck boxes' footprints),
// the re-fix delay, FIX noise statistics measured through the written NMEA log, wrong FIX.
#include "shared/sim/gnss_model.hpp"

#include <gtest/gtest.h>

#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "tests/support/test_support.hpp"
#include "tests/sim/receiver_run.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

using nmea::SolutionKind;

using GnssRun = test::ReceiverRun;

GnssRun runTinySurvey(const std::function<void(GnssConfig&)>& tweak = {}) { return test::runReceiver("tiny", 17, tweak); }

TEST(sim_gnss_model, EpochsAreWholeMultiplesOfThePeriod) {
  const GnssRun run = runTinySurvey();
  const double rate = run.scenario.gnss.rate_hz;
  ASSERT_GT(run.truth.size(), 500u);
  ASSERT_EQ(run.fixes.size(), run.truth.size());
  EXPECT_GE(run.truth.front().stamp_s, run.boat.startStamp());
  EXPECT_LT(run.truth.front().stamp_s, run.boat.startStamp() + 1.0 / rate);
  EXPECT_LE(run.truth.back().stamp_s, run.boat.endStamp());
  EXPECT_GT(run.truth.back().stamp_s, run.boat.endStamp() - 1.0 / rate);
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const double k = run.truth[i].stamp_s * rate;
    ASSERT_NEAR(k, std::round(k), 1e-5) << "epoch " << i << " at " << std::fixed << run.truth[i].stamp_s;
    EXPECT_EQ(run.fixes[i].stamp_s, run.truth[i].stamp_s);
    if (i > 0) {
      ASSERT_NEAR(run.truth[i].stamp_s - run.truth[i - 1].stamp_s, 1.0 / rate, 1e-6);
    }
  }
}

TEST(sim_gnss_model, NoSolutionUnderADeck) {
  const GnssRun run = runTinySurvey();
  std::vector<Box> decks;
  for (const auto& b : run.world.boxes)
    if (isDeck(b.surface) && (b.passes & 1u)) decks.push_back(b);
  ASSERT_FALSE(decks.empty());
  size_t under = 0, flagged = 0;
  for (const auto& e : run.truth) {
    const Eigen::Vector2d xy = e.p_map_antenna.head<2>();
    bool clearly_under = false, maybe_under = false;
    for (const auto& d : decks) {
      const bool above = d.center_m.z() - d.half_extents_m.z() > e.p_map_antenna.z();
      clearly_under = clearly_under || (above && test::insideFootprint(d, xy, 0.05));
      maybe_under = maybe_under || (above && test::insideFootprint(d, xy, -0.05));
    }
    if (clearly_under) {
      ++under;
      EXPECT_TRUE(e.deck_overhead) << "epoch at " << std::fixed << e.stamp_s;
    }
    if (e.deck_overhead) {
      ++flagged;
      EXPECT_TRUE(maybe_under) << "deck_overhead without a deck above, epoch at " << std::fixed << e.stamp_s;
      EXPECT_EQ(e.kind, SolutionKind::kNone);
      EXPECT_EQ(e.visible_satellites, 0);
    }
    if (clearly_under) {
      EXPECT_EQ(e.kind, SolutionKind::kNone) << "a solution under a deck at " << std::fixed << e.stamp_s;
    }
  }
  // The bridge (12 m) and the expressway (115 m) at ~2.6 m/s and 5 Hz: well over 200 epochs under cover.
  EXPECT_GT(under, 200u);
  std::printf("epochs %zu, under a deck %zu, flagged %zu\n", run.truth.size(), under, flagged);
  // And the NMEA side agrees: no position at those epochs.
  for (size_t i = 0; i < run.truth.size(); ++i)
    if (run.truth[i].deck_overhead) {
      EXPECT_EQ(run.fixes[i].kind, SolutionKind::kNone);
    }
}

TEST(sim_gnss_model, RefixNeedsTheConfiguredDelayOfGoodSky) {
  const GnssRun run = runTinySurvey();
  const GnssConfig& g = run.scenario.gnss;
  double last_bad = -1.0;  // last epoch that could not have been a FIX (too few satellites)
  bool in_fix = true;
  int refixes = 0;
  for (const auto& e : run.truth) {
    if (e.visible_satellites < g.fix_min_visible) {
      EXPECT_NE(e.kind, SolutionKind::kRtkFixed);
      last_bad = e.stamp_s;
      in_fix = false;
      continue;
    }
    if (e.kind == SolutionKind::kRtkFixed && !in_fix && last_bad > 0.0) {
      const double delay = e.stamp_s - last_bad;
      EXPECT_GE(delay, g.refix_delay_s - 1e-6) << "FIX again too soon at " << std::fixed << e.stamp_s;
      // With good sky throughout, it must not wait longer than the delay (plus one epoch).
      EXPECT_LE(delay, g.refix_delay_s + 1.0 / g.rate_hz + 1e-6);
      ++refixes;
      in_fix = true;
    }
    if (e.kind != SolutionKind::kRtkFixed && e.stamp_s - last_bad < g.refix_delay_s - 1e-6) {
      EXPECT_EQ(e.kind, SolutionKind::kRtkFloat) << "good sky while re-fixing reports FLOAT";
    }
  }
  EXPECT_GE(refixes, 2) << "after the bridge and after the expressway";
}

TEST(sim_gnss_model, WrongFixesAreMarkedAndOffByAtLeastTheConfiguredOffset) {
  const GnssRun run = runTinySurvey([](GnssConfig& g) {
    g.wrong_fix_per_hour = 3600.0;  // one starts at a fifth of the FIX epochs that are not already wrong
    g.wrong_fix_offset_m = {1.0, 1.5};
  });
  const geo::MapProjection projection(run.scenario.projection);
  size_t wrong = 0, right = 0;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const auto& e = run.truth[i];
    const auto& fix = run.fixes[i];
    if (e.kind != SolutionKind::kRtkFixed) {
      EXPECT_FALSE(e.wrong_fix);
      continue;
    }
    // The error measured from the reported position, not from the model's own error_m.
    const Eigen::Vector3d reported = projection.toMap({fix.latitude_deg, fix.longitude_deg, fix.altitudeEllipsoidal_m()});
    const Eigen::Vector3d error = reported - e.p_map_antenna;
    EXPECT_NEAR((error - e.error_m).norm(), 0.0, 1e-6);
    if (e.wrong_fix) {
      ++wrong;
      EXPECT_GT(error.norm(), run.scenario.gnss.wrong_fix_offset_m[0]) << "at " << std::fixed << e.stamp_s;
      EXPECT_GT(error.head<2>().norm(), run.scenario.gnss.wrong_fix_offset_m[0] - 0.1);
    } else {
      ++right;
      EXPECT_LT(error.head<2>().norm(), 0.15) << "a correct FIX (sigma 2.1 cm per axis) at " << std::fixed << e.stamp_s;
    }
  }
  EXPECT_GT(wrong, 50u);
  EXPECT_GT(right, 20u);
  std::printf("wrong FIX epochs %zu, correct FIX epochs %zu\n", wrong, right);
  // And without wrong fixes configured there are none.
  const GnssRun clean = runTinySurvey([](GnssConfig& g) { g.wrong_fix_per_hour = 0.0; });
  for (const auto& e : clean.truth) EXPECT_FALSE(e.wrong_fix);
}

// A long straight open-sky river with low buildings, so that nearly every epoch is FIX.
const std::string kOpenRiver = test::straightRiverScenario("[6, 9]", R"("correlation_time_s": 0.2, )");

using sim_gnss_files = ::rivermap::test::TempDirTest;

TEST_F(sim_gnss_files, FixErrorThroughTheWrittenFilesMatchesTheConfiguredNoise) {
  const ScenarioConfig scenario = parseScenarioJson(kOpenRiver, "open river");
  const World world = buildWorld(scenario);
  GenerateOptions options;
  options.write_lidar = false;
  const PassSummary summary = generatePass(scenario, world, 0, path("open"), options);
  const auto folder = path("open") / "survey";
  ASSERT_EQ(summary.folder, folder);

  const std::vector<nmea::GnssFix> fixes = nmea::readNmeaLog(folder / "gnss" / "gnss.nmea");
  const Trajectory antenna = io::readTum(folder / "ground_truth" / "T_map_antenna.tum");
  const auto epochs = test::readLines((folder / "ground_truth" / "gnss_epochs.csv").string(), true);
  ASSERT_EQ(fixes.size(), antenna.size());
  ASSERT_EQ(fixes.size(), epochs.size());
  const geo::MapProjection projection(scenario.projection);
  const GnssConfig& g = scenario.gnss;
  double sum_h2 = 0.0, sum_v2 = 0.0, sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
  double n = 0;
  for (size_t i = 0; i < fixes.size(); ++i) {
    const auto fields = test::splitCsv(epochs[i]);
    ASSERT_EQ(fields.size(), 8u);
    ASSERT_NEAR(fixes[i].stamp_s, antenna[i].stamp_s, 1e-3);
    ASSERT_NEAR(std::stod(fields[0]), antenna[i].stamp_s, 1e-3);
    if (fixes[i].kind != SolutionKind::kRtkFixed || fields[4] == "1") continue;  // FIX, not a wrong one
    const Eigen::Vector3d e =
        projection.toMap({fixes[i].latitude_deg, fixes[i].longitude_deg, fixes[i].altitudeEllipsoidal_m()}) -
        antenna[i].T_map_frame.translation();
    sum_h2 += e.head<2>().squaredNorm(), sum_v2 += e.z() * e.z();
    sum_x += e.x(), sum_y += e.y(), sum_z += e.z();
    ++n;
  }
  ASSERT_GT(n, 0.9 * static_cast<double>(fixes.size())) << "open sky should be FIX almost throughout";
  const double rmse_h = std::sqrt(sum_h2 / n), rmse_v = std::sqrt(sum_v2 / n);
  std::printf("FIX epochs %.0f of %zu: RMSE horizontal %.4f m (configured sqrt(2)*%.3f = %.4f), vertical %.4f m (%.3f)\n",
              n, fixes.size(), rmse_h, g.fix_sigma_horizontal_m, std::sqrt(2.0) * g.fix_sigma_horizontal_m, rmse_v,
              g.fix_sigma_vertical_m);
  EXPECT_NEAR(rmse_h, std::sqrt(2.0) * g.fix_sigma_horizontal_m, 0.2 * std::sqrt(2.0) * g.fix_sigma_horizontal_m);
  EXPECT_NEAR(rmse_v, g.fix_sigma_vertical_m, 0.2 * g.fix_sigma_vertical_m);
  EXPECT_LT(std::abs(sum_x / n), 0.25 * g.fix_sigma_horizontal_m);
  EXPECT_LT(std::abs(sum_y / n), 0.25 * g.fix_sigma_horizontal_m);
  EXPECT_LT(std::abs(sum_z / n), 0.25 * g.fix_sigma_vertical_m);
}

}  // namespace
}  // namespace rivermap::sim
