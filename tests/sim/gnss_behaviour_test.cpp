// The receiver's behaviour beyond its noise (gnss_errors.hpp), each effect measured in the generated fixes:
// the run with the effect is compared epoch by epoch with the same seed's run without it, whose noise stream
// is the same, so the difference of the reported positions is the effect alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "shared/sim/scenario_profile.hpp"
#include "tests/sim/receiver_run.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

using nmea::SolutionKind;

using Receiver = test::ReceiverRun;
using test::runReceiver;

void noChange(GnssConfig&) {}

/// Sample autocorrelation of `x` at `lag` samples, over its stretches of consecutive valid samples.
double autocorrelation(const std::vector<double>& x, const std::vector<bool>& valid, size_t lag) {
  double mean = 0.0, n = 0.0;
  for (size_t i = 0; i < x.size(); ++i)
    if (valid[i]) mean += x[i], n += 1.0;
  mean /= n;
  double c0 = 0.0, c_lag = 0.0, n0 = 0.0, n_lag = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!valid[i]) continue;
    c0 += (x[i] - mean) * (x[i] - mean), n0 += 1.0;
    if (i + lag < x.size() && valid[i + lag]) c_lag += (x[i] - mean) * (x[i + lag] - mean), n_lag += 1.0;
  }
  return (c_lag / n_lag) / (c0 / n0);
}

TEST(sim_gnss_behaviour, EasyProfileIsTheReceiverNoiseAlone) {
  const GnssConfig easy = scenarioProfile("easy", "test").gnss;
  EXPECT_EQ(easy.multipath_sigma_fix_m, 0.0);
  EXPECT_EQ(easy.float_bias_sigma_m, 0.0);
  EXPECT_EQ(easy.time_offset_s, 0.0);
  const GnssConfig river = scenarioProfile("river", "test").gnss;
  EXPECT_GT(river.multipath_sigma_fix_m, 0.0);
  EXPECT_GT(river.float_bias_sigma_m, 0.0);
  EXPECT_LT(river.reported_sigma_scale[0], 1.0);
  EXPECT_GT(river.reported_sigma_scale[1], 1.0);
  EXPECT_NE(test::errorOf([] { scenarioProfile("harsh", "scenario.profile"); }).find("scenario.profile: unknown profile 'harsh'"),
            std::string::npos);
}

TEST(sim_gnss_behaviour, MultipathExposureRisesFromOpenSkyToACanyon) {
  // 0 while at most 15 % of the constellation is hidden, then linear to 1 at 60 % hidden.
  EXPECT_EQ(multipathExposure(24, 24), 0.0);
  EXPECT_EQ(multipathExposure(21, 24), 0.0);                   // 12.5 % hidden
  EXPECT_NEAR(multipathExposure(18, 24), (0.25 - 0.15) / 0.45, 1e-12);
  EXPECT_NEAR(multipathExposure(12, 24), (0.5 - 0.15) / 0.45, 1e-12);
  EXPECT_EQ(multipathExposure(9, 24), 1.0);                    // 62.5 % hidden
  EXPECT_EQ(multipathExposure(0, 24), 1.0);
  EXPECT_EQ(multipathExposure(0, 0), 0.0);                     // no constellation: nothing to reflect
}

/// A long straight river between low buildings: open sky almost throughout.
const std::string kOpenRiver = test::straightRiverScenario("[6, 9]");

TEST(sim_gnss_behaviour, MultipathGrowsWhereTheSkyIsBlockedAndIsCorrelatedOverSeconds) {
  const auto multipath = [](GnssConfig& g) {
    g.multipath_sigma_fix_m = 0.05, g.multipath_sigma_float_m = 0.3, g.multipath_sigma_dgps_m = 1.5;
    g.multipath_correlation_time_s = 8.0;
  };
  // Pooled over seeds: the process is slow, one pass holds few independent stretches of it.
  double open_sum2 = 0.0, open_n = 0.0, blocked_sum2 = 0.0, blocked_n = 0.0, expected_blocked2 = 0.0;
  std::vector<double> along;
  std::vector<bool> valid;
  for (unsigned seed : {3u, 4u, 5u, 6u}) {
    const Receiver plain = runReceiver("tiny", seed, noChange);
    const Receiver with = runReceiver("tiny", seed, multipath);
    ASSERT_EQ(plain.fixes.size(), with.fixes.size());
    for (size_t i = 0; i < plain.fixes.size(); ++i) {
      const bool fix = with.truth[i].kind == SolutionKind::kRtkFixed;
      const Eigen::Vector3d d = with.reported_m[i] - plain.reported_m[i];
      valid.push_back(fix);
      along.push_back(fix ? d.x() : 0.0);
      if (!fix) continue;
      const double exposure = multipathExposure(with.truth[i].visible_satellites, with.scenario.gnss.satellites);
      if (exposure == 0.0) {
        open_sum2 += d.head<2>().squaredNorm(), open_n += 1.0;
      } else if (exposure > 0.3) {
        blocked_sum2 += d.head<2>().squaredNorm(), blocked_n += 1.0;
        expected_blocked2 += 2.0 * std::pow(exposure * 0.05, 2);
      }
    }
    valid.push_back(false), along.push_back(0.0);  // no lag across passes
  }
  ASSERT_GT(blocked_n, 100.0);
  const double blocked_rms = std::sqrt(blocked_sum2 / blocked_n), expected_rms = std::sqrt(expected_blocked2 / blocked_n);
  double open_rms = open_n > 0 ? std::sqrt(open_sum2 / open_n) : 0.0;
  const double rho_1s = autocorrelation(along, valid, 5), rho_8s = autocorrelation(along, valid, 40);
  std::printf("FIX multipath: blocked sky %.0f epochs RMS %.4f m (expected %.4f), open sky %.0f epochs RMS %.4f m; "
              "autocorrelation 1 s %.2f (exp(-1/8) = 0.88), 8 s %.2f (0.37)\n",
              blocked_n, blocked_rms, expected_rms, open_n, open_rms, rho_1s, rho_8s);
  EXPECT_NEAR(blocked_rms, expected_rms, 0.35 * expected_rms);
  // tiny's banks are built up to 45 m: none of its FIX epochs is in a sky as open as the low-rise river's.
  const std::string open_path = ::testing::TempDir() + "/open_river.json";
  { std::ofstream(open_path) << kOpenRiver; }
  const Receiver open_plain = runReceiver(open_path, 3, noChange), open_with = runReceiver(open_path, 3, multipath);
  for (size_t i = 0; i < open_plain.fixes.size(); ++i) {
    if (open_with.truth[i].kind != SolutionKind::kRtkFixed ||
        multipathExposure(open_with.truth[i].visible_satellites, open_with.scenario.gnss.satellites) > 0.0)
      continue;
    open_sum2 += (open_with.reported_m[i] - open_plain.reported_m[i]).head<2>().squaredNorm(), open_n += 1.0;
  }
  open_rms = std::sqrt(open_sum2 / std::max(open_n, 1.0));
  std::printf("open sky %.0f FIX epochs: multipath RMS %.6f m\n", open_n, open_rms);
  EXPECT_GT(open_n, 500.0);
  EXPECT_LT(open_rms, 1e-6) << "no multipath where nothing blocks the sky";
  EXPECT_GT(rho_1s, 0.75);
  EXPECT_LT(rho_8s, 0.7);
}

/// A river between taller buildings where the receiver never resolves the ambiguities (FIX needs every
/// satellite): FLOAT throughout.
const std::string kFloatRiver =
    test::straightRiverScenario("[20, 30]", R"("fix_min_visible": 24, "float_min_visible": 6, )");

TEST(sim_gnss_behaviour, FloatBiasWandersSlowlyNotAsWhiteNoise) {
  const std::string path = ::testing::TempDir() + "/float_river.json";
  { std::ofstream(path) << kFloatRiver; }
  const auto bias = [](GnssConfig& g) { g.float_bias_sigma_m = 0.25, g.float_bias_correlation_time_s = 30.0; };
  std::vector<double> east;
  std::vector<bool> valid;
  double sum2 = 0.0, n = 0.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Receiver plain = runReceiver(path, seed, noChange);
    const Receiver with = runReceiver(path, seed, bias);
    for (size_t i = 0; i < plain.fixes.size(); ++i) {
      const bool floating = with.truth[i].kind == SolutionKind::kRtkFloat;
      const Eigen::Vector3d d = with.reported_m[i] - plain.reported_m[i];
      valid.push_back(floating), east.push_back(floating ? d.x() : 0.0);
      if (floating) sum2 += d.head<2>().squaredNorm(), n += 1.0;
    }
    valid.push_back(false), east.push_back(0.0);
  }
  ASSERT_GT(n, 1800.0) << "FLOAT nearly throughout";
  const double rms_per_axis = std::sqrt(sum2 / n / 2.0);
  const double rho_1s = autocorrelation(east, valid, 5), rho_30s = autocorrelation(east, valid, 150);
  std::printf("FLOAT bias: %.0f epochs, RMS per axis %.3f m (configured 0.25), autocorrelation 1 s %.3f "
              "(exp(-1/30) = 0.967), 30 s %.2f (0.37)\n", n, rms_per_axis, rho_1s, rho_30s);
  EXPECT_NEAR(rms_per_axis, 0.25, 0.1);
  EXPECT_GT(rho_1s, 0.93) << "a bias, not white noise";
  EXPECT_LT(rho_30s, 0.75);
  EXPECT_GT(rho_30s, -0.2);
}

TEST(sim_gnss_behaviour, ReFixesAreWrongAtTheConfiguredRate) {
  const auto always = [](GnssConfig& g) {
    g.wrong_fix_per_hour = 0.0, g.wrong_refix_probability = 1.0, g.wrong_fix_offset_m = {0.4, 0.8};
  };
  const Receiver run = runReceiver("tiny", 3, always);
  int refixes = 0, wrong_refixes = 0;
  for (size_t i = 1; i < run.truth.size(); ++i) {
    const bool refix = run.truth[i].kind == SolutionKind::kRtkFixed && run.truth[i - 1].kind != SolutionKind::kRtkFixed;
    if (!refix) continue;
    ++refixes;
    const Eigen::Vector3d error = run.reported_m[i] - run.truth[i].p_map_antenna;
    if (run.truth[i].wrong_fix && error.head<2>().norm() > 0.3) ++wrong_refixes;
  }
  EXPECT_GE(refixes, 2) << "after the bridge and the expressway";
  EXPECT_EQ(wrong_refixes, refixes) << "probability 1: every re-fix wrong, by at least the configured offset";
  const Receiver never = runReceiver("tiny", 3, [](GnssConfig& g) { g.wrong_fix_per_hour = 0.0; });
  for (const auto& e : never.truth) EXPECT_FALSE(e.wrong_fix);
}

TEST(sim_gnss_behaviour, ReportedSigmaIsSometimesOptimisticSometimesPessimistic) {
  const auto scaled = [](GnssConfig& g) { g.reported_sigma_scale = {0.5, 2.0}; };
  const Receiver plain = runReceiver("tiny", 4, noChange), with = runReceiver("tiny", 4, scaled);
  double lowest = 10.0, highest = 0.0, last_change_s = -1.0, shortest_segment_s = 1e9, previous = 0.0;
  for (size_t i = 0; i < plain.fixes.size(); ++i) {
    if (!plain.fixes[i].hasPosition()) continue;
    EXPECT_NEAR((with.reported_m[i] - plain.reported_m[i]).norm(), 0.0, 1e-9) << "the position is not changed";
    // GST carries 3 decimals: the ratio is meaningful where the sigma is well above that.
    if (plain.fixes[i].sigma_latitude_m < 0.02) continue;
    const double ratio = with.fixes[i].sigma_latitude_m / plain.fixes[i].sigma_latitude_m;
    lowest = std::min(lowest, ratio), highest = std::max(highest, ratio);
    if (std::abs(ratio - previous) > 0.05) {
      if (last_change_s > 0.0) shortest_segment_s = std::min(shortest_segment_s, plain.fixes[i].stamp_s - last_change_s);
      last_change_s = plain.fixes[i].stamp_s, previous = ratio;
    }
  }
  std::printf("reported / true sigma from %.2f to %.2f, shortest constant stretch %.1f s\n", lowest, highest,
              shortest_segment_s);
  EXPECT_GE(lowest, 0.5 - 0.02);
  EXPECT_LE(highest, 2.0 + 0.02);
  EXPECT_GT(highest / lowest, 1.5) << "over a 160 s pass the factor changes several times";
}

TEST(sim_gnss_behaviour, AClockOffsetPutsTheFixWhereTheAntennaWasEarlier) {
  const auto offset = [](GnssConfig& g) { g.time_offset_s = 0.1; };
  const Receiver plain = runReceiver("tiny", 5, noChange), with = runReceiver("tiny", 5, offset);
  const double start = plain.fixes.front().stamp_s, end = plain.fixes.back().stamp_s;
  std::vector<double> lag_s;
  for (size_t i = 0; i < plain.fixes.size(); ++i) {
    const nmea::GnssFix& fix = plain.fixes[i];
    if (!fix.hasPosition() || fix.speed_mps < 1.0 || fix.stamp_s < start + 1.0 || fix.stamp_s > end - 1.0) continue;
    const Eigen::Vector3d d = with.reported_m[i] - plain.reported_m[i];
    const double course = fix.course_deg * test::kDeg;  // clockwise from north
    const Eigen::Vector2d forward(std::sin(course), std::cos(course));
    // Behind along the course by the speed times the offset; the antenna's lever arm turning with the boat
    // adds a few centimetres per second in bends.
    EXPECT_NEAR(d.head<2>().dot(forward), -0.1 * fix.speed_mps, 0.03) << "at " << std::fixed << fix.stamp_s;
    lag_s.push_back(-d.head<2>().dot(forward) / fix.speed_mps);
  }
  ASSERT_GT(lag_s.size(), 300u);
  std::nth_element(lag_s.begin(), lag_s.begin() + lag_s.size() / 2, lag_s.end());
  std::printf("clock offset 0.1 s: median lag measured from the positions %.4f s\n", lag_s[lag_s.size() / 2]);
  EXPECT_NEAR(lag_s[lag_s.size() / 2], 0.1, 0.002);
}

TEST(sim_gnss_behaviour, AColdStartGivesNothingThenSingleThenFloatBeforeTheFirstFix) {
  const auto cold = [](GnssConfig& g) { g.cold_start_s = 30.0; };
  const Receiver plain = runReceiver("tiny", 6, noChange), run = runReceiver("tiny", 6, cold);
  const double start = run.truth.front().stamp_s;
  double first_fix_s = -1.0, first_possible_s = -1.0;  // the latter: the warm receiver's first FIX after 30 s
  for (size_t i = 0; i < run.truth.size(); ++i) {
    const GnssEpochTruth& e = run.truth[i];
    const double since = e.stamp_s - start;
    if (since < 2.9) {
      EXPECT_EQ(e.kind, SolutionKind::kNone) << since;
    }
    if (since > 3.1 && since < 8.9 && e.visible_satellites >= 4) {
      EXPECT_EQ(e.kind, SolutionKind::kSingle) << since;
    }
    if (since < 30.0) {
      EXPECT_NE(e.kind, SolutionKind::kRtkFixed) << since;
    } else {
      EXPECT_EQ(e.kind, plain.truth[i].kind) << "warm after the cold start, at " << since;
    }
    if (first_fix_s < 0.0 && e.kind == SolutionKind::kRtkFixed) first_fix_s = since;
    if (first_possible_s < 0.0 && since >= 30.0 && plain.truth[i].kind == SolutionKind::kRtkFixed) first_possible_s = since;
  }
  std::printf("cold start 30 s: first FIX %.1f s after the start\n", first_fix_s);
  EXPECT_GE(first_fix_s, 30.0);
  EXPECT_EQ(first_fix_s, first_possible_s);
}

}  // namespace
}  // namespace rivermap::sim
