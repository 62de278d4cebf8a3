// Boat motion of the tiny and demo passes: speed, roll and pitch, stops, and staying in the water. Speeds come
// from finite differences of the positions, angles from the rotation matrices.
#include "shared/sim/boat_motion.hpp"

#include <gtest/gtest.h>

#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

struct PassMotion {
  std::string label;
  PassConfig pass;
  Route route;
  BoatTrajectory boat;
};

std::vector<PassMotion> allPasses(const std::vector<World>*& worlds_out) {
  static std::vector<World> worlds;
  static std::vector<PassMotion> out;
  if (out.empty()) {
    for (const char* name : {"tiny", "demo"}) {
      const ScenarioConfig scenario = loadScenario(name);
      worlds.push_back(buildWorld(scenario));
    }
    int w = 0;
    for (const char* name : {"tiny", "demo"}) {
      const ScenarioConfig scenario = loadScenario(name);
      for (size_t p = 0; p < scenario.passes.size(); ++p) {
        const PassConfig& pass = scenario.passes[p];
        Route route = buildRoute(worlds[static_cast<size_t>(w)], pass);
        BoatTrajectory boat = BoatTrajectory::generate(route, pass, parseUtc(pass.start_utc, "test"), 100u + static_cast<unsigned>(p));
        out.push_back({std::string(name) + " " + pass.name, pass, std::move(route), std::move(boat)});
      }
      ++w;
    }
  }
  worlds_out = &worlds;
  return out;
}

const World& worldOf(const std::string& label) {
  const std::vector<World>* worlds = nullptr;
  allPasses(worlds);
  return (*worlds)[label.rfind("tiny", 0) == 0 ? 0 : 1];
}

const std::vector<PassMotion>& passes() {
  const std::vector<World>* worlds = nullptr;
  static const std::vector<PassMotion> all = allPasses(worlds);
  return all;
}

// Stops as [begin, end] stamps: runs where the body's xy does not move.
std::vector<std::pair<double, double>> stopsOf(const BoatTrajectory& boat) {
  std::vector<std::pair<double, double>> stops;
  const auto& s = boat.samples();
  size_t i = 1;
  while (i < s.size()) {
    if ((s[i].position_m.head<2>() - s[i - 1].position_m.head<2>()).norm() > 1e-9) {
      ++i;
      continue;
    }
    const size_t begin = i - 1;
    while (i < s.size() && (s[i].position_m.head<2>() - s[i - 1].position_m.head<2>()).norm() <= 1e-9) ++i;
    stops.emplace_back(s[begin].stamp_s, s[i - 1].stamp_s);
  }
  return stops;
}

TEST(sim_boat_motion, CruisingSpeedWithinTheConfiguredRange) {
  for (const auto& m : passes()) {
    const auto& s = m.boat.samples();
    const auto stops = stopsOf(m.boat);
    double lo = 1e9, hi = 0.0;
    // Ground speed over 1 s windows (200 samples), away from stops (braking ~10 s, accelerating ~20 s).
    for (size_t i = 0; i + 200 < s.size(); i += 20) {
      const double t = s[i].stamp_s;
      bool near_stop = t - s.front().stamp_s < 1.0;
      for (const auto& [b, e] : stops) near_stop = near_stop || (t > b - 15.0 && t < e + 25.0);
      if (near_stop) continue;
      const double v = (s[i + 200].position_m.head<2>() - s[i].position_m.head<2>()).norm() / (s[i + 200].stamp_s - t);
      lo = std::min(lo, v / test::kKnot_mps), hi = std::max(hi, v / test::kKnot_mps);
    }
    std::printf("%s: cruising %.3f-%.3f kn, %zu stops, %.0f s\n", m.label.c_str(), lo, hi, stops.size(),
                m.boat.endStamp() - m.boat.startStamp());
    EXPECT_GE(lo, m.pass.speed_kn[0] - 0.02) << m.label;
    EXPECT_LE(hi, m.pass.speed_kn[1] + 0.02) << m.label;
    EXPECT_GT(hi - lo, 0.3) << m.label << ": the speed should vary within the range";
  }
}

TEST(sim_boat_motion, RollAndPitchSmallAndSmooth) {
  for (const auto& m : passes()) {
    const auto& s = m.boat.samples();
    double worst = 0.0, worst_rate = 0.0;
    for (size_t i = 0; i < s.size(); ++i) {
      const Eigen::Matrix3d R = s[i].orientation.toRotationMatrix();
      worst = std::max({worst, std::abs(test::rollOf(R)), std::abs(test::pitchOf(R))});
      if (i + 40 < s.size()) {  // 0.2 s at 200 Hz
        const Eigen::Matrix3d R2 = s[i + 40].orientation.toRotationMatrix();
        worst_rate = std::max({worst_rate, std::abs(test::rollOf(R2) - test::rollOf(R)),
                               std::abs(test::pitchOf(R2) - test::pitchOf(R))});
      }
    }
    std::printf("%s: |roll|,|pitch| <= %.3f deg, change per 0.2 s <= %.3f deg\n", m.label.c_str(), worst / test::kDeg,
                worst_rate / test::kDeg);
    EXPECT_LE(worst, 3.0 * test::kDeg) << m.label;
    EXPECT_GT(worst, 1.0 * test::kDeg) << m.label << ": the boat should roll and pitch at all";
    EXPECT_LE(worst_rate, 0.3 * test::kDeg) << m.label;
  }
}

TEST(sim_boat_motion, StopsLastTheirConfiguredDurationWhereConfigured) {
  for (const auto& m : passes()) {
    auto configured = m.pass.stops;
    std::sort(configured.begin(), configured.end(), [](auto& a, auto& b) { return a.at_fraction < b.at_fraction; });
    const auto stops = stopsOf(m.boat);
    ASSERT_EQ(stops.size(), configured.size()) << m.label;
    for (size_t k = 0; k < stops.size(); ++k) {
      const auto [b, e] = stops[k];
      EXPECT_NEAR(e - b, configured[k].duration_s, 0.02) << m.label << " stop " << k;
      EXPECT_NEAR(m.boat.travelled_m(b), configured[k].at_fraction * m.route.path.length_m(), 1.0) << m.label;
      // The boat turns on the spot by turn_deg and back (yaw also wiggles by < 2 deg over a stop).
      const double yaw0 = test::yawOf(m.boat.T_map_body(b).linear());
      double turned = 0.0;
      for (double t = b; t <= e; t += 0.05)
        turned = std::max(turned, std::abs(std::remainder(test::yawOf(m.boat.T_map_body(t).linear()) - yaw0, 2 * M_PI)));
      EXPECT_NEAR(turned / test::kDeg, configured[k].turn_deg, 2.5) << m.label << " stop " << k;
      for (double t = b + 0.01; t < e; t += 0.5) EXPECT_LT(m.boat.velocity_mps(t).head<2>().norm(), 1e-9);
    }
  }
}

TEST(sim_boat_motion, BoatStaysInTheWater) {
  for (const auto& m : passes()) {
    const World& world = worldOf(m.label);
    const auto& s = m.boat.samples();
    double worst = -1e9;
    for (size_t i = 0; i < s.size(); i += 10) worst = std::max(worst, world.signedDistanceToWater_m(s[i].position_m.head<2>()));
    std::printf("%s: closest approach to a bank %.2f m\n", m.label.c_str(), -worst);
    EXPECT_LT(worst, -1.0) << m.label;
    // The pass covers its route: it ends at the route's end.
    EXPECT_NEAR(s.back().travelled_m, m.route.path.length_m(), 0.1) << m.label;
    EXPECT_NEAR((s.back().position_m.head<2>() - m.route.path.points().back()).norm(), 0.0,
                m.pass.lateral_wander_fraction * 40.0 + 0.1);
  }
}

TEST(sim_boat_motion, InterpolationBetweenSamples) {
  const auto& m = passes().front();
  const auto& s = m.boat.samples();
  ASSERT_GT(s.size(), 1000u);
  EXPECT_NEAR(s[1].stamp_s - s[0].stamp_s, 0.005, 1e-6);  // 200 Hz (stamps near 1.7e9 s keep ~0.2 us)
  const double t = 0.5 * (s[500].stamp_s + s[501].stamp_s);
  const Eigen::Vector3d mid = 0.5 * (s[500].position_m + s[501].position_m);
  EXPECT_NEAR((m.boat.T_map_body(t).translation() - mid).norm(), 0.0, 1e-5);
  EXPECT_NEAR((m.boat.T_map_body(s[700].stamp_s).translation() - s[700].position_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR((m.boat.velocity_mps(t) - (s[501].position_m - s[500].position_m) * 200.0).norm(), 0.0, 1e-9);
}


// A boat leaving its pontoon: at rest for rest_s (heading and position held but for the waves), then up to
// the cruise speed no faster than acceleration_mps2, where the pass says. Speeds from finite differences.
TEST(sim_boat_motion, AStartFromRestWaitsThenAcceleratesAtTheConfiguredRate) {
  const Route route = test::straightRoute({0.0, 0.0}, {400.0, 0.0}, 30.0);
  PassConfig pass = test::simplePass();
  pass.start_speed_kn = 0.0;
  pass.rest_s = 5.0;
  pass.acceleration_mps2 = 0.5;
  pass.speed_kn = {7.7, 7.8};  // 4 m/s
  const BoatTrajectory boat = BoatTrajectory::generate(route, pass, 1000.0, 3u);
  const auto speed = [&](double t) {
    return (boat.T_map_body(t + 0.05).translation() - boat.T_map_body(t - 0.05).translation()).head<2>().norm() / 0.1;
  };
  for (double t = 1000.1; t < 1004.9; t += 0.5) EXPECT_LT(speed(t), 1e-9) << "t " << t - 1000.0;
  EXPECT_NEAR(speed(1007.0), 1.0, 0.1);   // 2 s after leaving at 0.5 m/s^2
  EXPECT_NEAR(speed(1011.0), 3.0, 0.1);
  EXPECT_NEAR(speed(1015.0), 3.98, 0.05);  // cruising from 13 s
  double worst_acceleration = 0.0;
  for (double t = 1000.2; t < 1030.0; t += 0.1) worst_acceleration = std::max(worst_acceleration, std::abs(speed(t + 0.1) - speed(t)) / 0.1);
  EXPECT_LT(worst_acceleration, 0.55);
  // Under way by default: the first samples already move at the cruise speed.
  const BoatTrajectory under_way = BoatTrajectory::generate(route, test::simplePass(), 1000.0, 3u);
  EXPECT_GT(under_way.samples().front().speed_mps, 4.6 * test::kKnot_mps);
}

// A crabbing boat points 3-5 deg off its course over ground the whole pass; without crab_deg the bow follows
// the course but for the yaw wiggle (under 2 deg).
TEST(sim_boat_motion, ACrabbingBoatsHeadingDiffersFromItsCourse) {
  const Route route = test::straightRoute({0.0, 0.0}, {600.0, 0.0}, 30.0);
  PassConfig pass = test::simplePass();
  pass.lateral_wander_fraction = 0.0;
  const auto crabOf = [&](const BoatTrajectory& boat) {
    std::vector<double> crab_deg;
    for (double t = boat.startStamp() + 1.0; t < boat.endStamp() - 1.0; t += 0.5) {
      const Eigen::Vector3d v = boat.velocity_mps(t);
      const double course = std::atan2(v.y(), v.x());
      crab_deg.push_back(std::remainder(test::yawOf(boat.T_map_body(t).linear()) - course, 2.0 * M_PI) / test::kDeg);
    }
    return crab_deg;
  };
  for (double c : crabOf(BoatTrajectory::generate(route, pass, 0.0, 9u))) EXPECT_LT(std::abs(c), 2.0);
  pass.crab_deg = {3.0, 5.0};
  double lo = 90.0, hi = -90.0;
  for (double c : crabOf(BoatTrajectory::generate(route, pass, 0.0, 9u))) lo = std::min(lo, c), hi = std::max(hi, c);
  EXPECT_GT(lo, 3.0 - 1.7);  // the yaw wiggle rides on the crab
  EXPECT_LT(hi, 5.0 + 1.7);
  EXPECT_GT(hi - lo, 1.0);   // it varies
}

// Short waves and wakes: the roll and pitch they add (the run with them minus the same seed's run without,
// whose slow swell is the same) oscillate with periods in the configured range, at about the configured size.
TEST(sim_boat_motion, ShortWavesRollAndPitchTheBoatWithPeriodsOfSeconds) {
  const Route route = test::straightRoute({0.0, 0.0}, {600.0, 0.0}, 30.0);
  PassConfig calm = test::simplePass();
  PassConfig waves = calm;
  waves.wave_roll_deg = 2.0, waves.wave_pitch_deg = 1.0, waves.wave_period_s = {2.0, 6.0};
  const BoatTrajectory a = BoatTrajectory::generate(route, calm, 0.0, 12u), b = BoatTrajectory::generate(route, waves, 0.0, 12u);
  ASSERT_EQ(a.samples().size(), b.samples().size());
  for (const auto& [axis, amplitude_deg] : {std::pair{0, 2.0}, std::pair{1, 1.0}}) {
    double sum2 = 0.0, peak = 0.0, previous = 0.0, first_crossing_s = -1.0, last_crossing_s = 0.0;
    int crossings = 0;
    for (size_t i = 0; i < a.samples().size(); ++i) {
      const Eigen::Matrix3d Ra = a.samples()[i].orientation.toRotationMatrix(), Rb = b.samples()[i].orientation.toRotationMatrix();
      const double d = axis == 0 ? test::rollOf(Rb) - test::rollOf(Ra) : test::pitchOf(Rb) - test::pitchOf(Ra);
      sum2 += d * d, peak = std::max(peak, std::abs(d));
      if (i > 0 && (previous < 0.0) != (d < 0.0)) {
        const double t = a.samples()[i].stamp_s;
        if (first_crossing_s < 0.0) first_crossing_s = t;
        last_crossing_s = t, ++crossings;
      }
      previous = d;
    }
    const double rms_deg = std::sqrt(sum2 / static_cast<double>(a.samples().size())) / test::kDeg;
    const double mean_period_s = 2.0 * (last_crossing_s - first_crossing_s) / (crossings - 1);
    std::printf("%s from waves: RMS %.2f deg, peak %.2f deg (amplitude %.1f), mean period %.2f s over %d crossings\n",
                axis == 0 ? "roll" : "pitch", rms_deg, peak / test::kDeg, amplitude_deg, mean_period_s, crossings);
    EXPECT_GT(rms_deg, 0.3 * amplitude_deg);
    EXPECT_LT(rms_deg, 0.6 * amplitude_deg);
    EXPECT_LT(peak / test::kDeg, 1.3 * amplitude_deg);
    // The sum of two sinusoids crosses zero at least as often as its slower one; at most as its faster one
    // (plus the rare extra crossings near a beat's minimum).
    EXPECT_GT(mean_period_s, 1.5);
    EXPECT_LT(mean_period_s, 6.5);
  }
}

}  // namespace
}  // namespace rivermap::sim
