// LiDAR model in a hand-built "room" (two long side walls 10 m from the route, end walls ahead and behind),
// checked point by point against ray-plane intersections computed here from the boat's true pose.
#include "shared/sim/lidar_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <optional>
#include <regex>

#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

using test::makeBox;

constexpr double kSide_m = 10.0;     // inner faces of the side walls at x = +-10
constexpr double kAhead_m = 100.0;   // end wall face at y = 100
constexpr double kBehind_m = -40.0;  // end wall face at y = -40
constexpr double kTop_m = 8.0;       // wall tops

std::vector<Box> roomBoxes() {
  const double zc = 0.5 * (kTop_m - 30.0), hz = 0.5 * (kTop_m + 30.0);  // from z = -30 to the top
  return {makeBox({kSide_m + 0.3, 30, zc}, {0.3, 80, hz}), makeBox({-kSide_m - 0.3, 30, zc}, {0.3, 80, hz}),
          makeBox({0, kAhead_m + 0.3, zc}, {11, 0.3, hz}), makeBox({0, kBehind_m - 0.3, zc}, {11, 0.3, hz})};
}

/// Range along the unit ray (map frame) to the room's walls, or none when it leaves over the top or meets the
/// water first (water level 0).
std::optional<double> expectedRange(const Eigen::Vector3d& o, const Eigen::Vector3d& u) {
  double t = std::numeric_limits<double>::infinity();
  if (u.x() > 1e-12) t = std::min(t, (kSide_m - o.x()) / u.x());
  if (u.x() < -1e-12) t = std::min(t, (-kSide_m - o.x()) / u.x());
  if (u.y() > 1e-12) t = std::min(t, (kAhead_m - o.y()) / u.y());
  if (u.y() < -1e-12) t = std::min(t, (kBehind_m - o.y()) / u.y());
  if (o.z() + t * u.z() > kTop_m) return std::nullopt;
  if (u.z() < 0.0 && -o.z() / u.z() < t) return std::nullopt;
  return t;
}

LidarConfig cleanConfig() {
  LidarConfig c;
  c.name = "vlp32c";
  c.model = "VLP-32C";
  c.T_body_sensor.translation_m = Eigen::Vector3d(0, 0, 1.8);
  c.range_noise_m = 0.03;
  c.spike_fraction = 0.0;
  c.dropout_fraction = 0.0;
  c.mixed_pixel_probability = 0.0;
  c.water_return_probability = 0.0;
  return c;
}

class sim_lidar_model : public ::testing::Test {
 protected:
  void SetUp() override {
    PassConfig pass = test::simplePass();
    pass.lateral_wander_fraction = 0.0;
    boat_ = BoatTrajectory::generate(test::straightRoute({0, 0}, {0, 60}, 20.0), pass, 1000.0, 3);
  }

  struct PointCheck {
    Eigen::Vector3d origin, direction;  // map frame, at the firing time
    double range;                       // measured
    std::optional<double> expected;
  };
  std::vector<PointCheck> check(const LidarConfig& config, double stamp, const io::LidarCloud& cloud) const {
    const Eigen::Isometry3d T_body_sensor = config.T_body_sensor.transform();
    std::vector<PointCheck> out;
    for (const auto& p : cloud) {
      const Eigen::Vector3d ps(p.x, p.y, p.z);
      const Eigen::Isometry3d T = boat_.T_map_body(stamp + p.t) * T_body_sensor;
      PointCheck c{T.translation(), T.linear() * ps.normalized(), ps.norm(), std::nullopt};
      c.expected = expectedRange(c.origin, c.direction);
      out.push_back(c);
    }
    return out;
  }

  BoatTrajectory boat_ = BoatTrajectory::generate(test::straightRoute({0, 0}, {0, 5}, 20.0), test::simplePass(), 0.0, 1);
  const std::vector<Box> boxes_ = roomBoxes();
  const RayCaster caster_{boxes_, 0};
};

TEST_F(sim_lidar_model, ElevationZeroBeamReturnsThePerpendicularDistance) {
  const LidarConfig config = cleanConfig();
  const LidarModel model(config, caster_, 0.0);
  io::LidarCloud cloud;
  int checked = 0;
  for (double stamp : {1002.0, 1005.0, 1010.0}) {
    model.scan(boat_, stamp, 77 + static_cast<std::uint64_t>(stamp), cloud);
    const auto checks = check(config, stamp, cloud);
    for (size_t i = 0; i < cloud.size(); ++i) {
      const auto& p = cloud[i];
      const double elevation = std::asin(p.z / checks[i].range);
      if (std::abs(elevation) > 1e-4) continue;  // the laser at 0 degrees only
      // The beam within 1 degree of a side wall's normal: range = perpendicular distance.
      const Eigen::Vector3d& u = checks[i].direction;
      if (std::abs(u.y()) > std::sin(1.0 * test::kDeg) * std::hypot(u.x(), u.y())) continue;
      const double side = checks[i].direction.x() > 0 ? kSide_m : -kSide_m;
      const double perpendicular = std::abs(side - checks[i].origin.x());
      EXPECT_NEAR(checks[i].range, perpendicular / std::abs(checks[i].direction.x()), 4 * config.range_noise_m);
      // And against the room's layout alone (roll/pitch move the sensor by < 0.1 m and tilt the beam < 3 deg).
      EXPECT_NEAR(checks[i].range, kSide_m, 4 * config.range_noise_m + 0.12);
      ++checked;
    }
  }
  EXPECT_GE(checked, 20) << "both walls, a few azimuth steps each, three sweeps";
}

TEST_F(sim_lidar_model, RangeErrorHasConfiguredNoiseAndPointsLieOnTheWalls) {
  const LidarConfig config = cleanConfig();
  const LidarModel model(config, caster_, 0.0);
  io::LidarCloud cloud;
  double sum = 0.0, sum2 = 0.0, worst = 0.0, worst_end_wall = 0.0;
  size_t n = 0, end_wall = 0, unexplained = 0;
  for (double stamp : {1001.0, 1006.0, 1012.0}) {
    const ScanCounts counts = model.scan(boat_, stamp, 5 + static_cast<std::uint64_t>(stamp), cloud);
    EXPECT_EQ(counts.rays, 32u * model.stepsPerSweep());
    EXPECT_EQ(counts.returns, cloud.size());
    EXPECT_EQ(counts.spikes + counts.dropped + counts.water_returns + counts.mixed_pixels, 0u);
    for (const auto& c : check(config, stamp, cloud)) {
      if (!c.expected) {
        // A ray that only grazes the top edge may go either way; anything else is a point where nothing is.
        const double top_miss = c.origin.z() + c.range * c.direction.z() - kTop_m;
        if (std::abs(top_miss) > 0.05) ++unexplained;
        continue;
      }
      const double e = c.range - *c.expected;
      sum += e, sum2 += e * e, ++n;
      worst = std::max(worst, std::abs(e));
      if (std::abs(c.direction.y()) > 0.9) ++end_wall, worst_end_wall = std::max(worst_end_wall, std::abs(e));
    }
  }
  ASSERT_GT(n, 30000u);
  const double mean = sum / static_cast<double>(n), sd = std::sqrt(sum2 / static_cast<double>(n) - mean * mean);
  std::printf("points %zu, mean error %.5f m, sd %.5f m (configured %.3f), worst %.4f m, end wall %zu (worst %.4f)\n", n,
              mean, sd, config.range_noise_m, worst, end_wall, worst_end_wall);
  EXPECT_EQ(unexplained, 0u);
  EXPECT_LT(std::abs(mean), 0.002);
  EXPECT_NEAR(sd, config.range_noise_m, 0.2 * config.range_noise_m);
  EXPECT_LT(worst, 6 * config.range_noise_m);
  // End walls lie along the motion (2.4-2.8 m/s): a sweep drawn from one pose would be off by up to 0.28 m.
  EXPECT_GT(end_wall, 300u);
  EXPECT_LT(worst_end_wall, 6 * config.range_noise_m);
}

TEST_F(sim_lidar_model, PointTimesSpanTheSweepAndFollowTheRotor) {
  const LidarConfig config = cleanConfig();
  const LidarModel model(config, caster_, 0.0);
  io::LidarCloud cloud;
  model.scan(boat_, 1004.0, 9, cloud);
  ASSERT_FALSE(cloud.empty());
  float t_min = 1.0f, t_max = -1.0f;
  std::map<int, float> last_t;
  double worst_azimuth_deg = 0.0;
  for (const auto& p : cloud) {
    t_min = std::min(t_min, p.t);
    t_max = std::max(t_max, p.t);
    ASSERT_GE(p.t, 0.0f);
    ASSERT_LT(p.t, 0.1f);
    auto it = last_t.find(p.ring);
    if (it != last_t.end()) {
      EXPECT_GT(p.t, it->second) << "ring " << p.ring << ": times must increase";
    }
    last_t[p.ring] = p.t;
    // A 10 Hz clockwise rotor: azimuth (clockwise from x) = 360 deg * 10 Hz * t, give or take the lasers'
    // azimuth offsets (<= 4.2 deg) and the firing offsets within a sequence (< 0.13 deg).
    const double azimuth = std::atan2(-p.y, p.x);
    const double rotor = 2.0 * M_PI * config.rate_hz * p.t;
    const double diff = std::remainder(azimuth - rotor, 2.0 * M_PI);
    worst_azimuth_deg = std::max(worst_azimuth_deg, std::abs(diff) / test::kDeg);
  }
  EXPECT_LT(t_min, 0.002f);
  EXPECT_GT(t_max, 0.098f);
  EXPECT_LT(worst_azimuth_deg, 4.5);
  EXPECT_GT(worst_azimuth_deg, 3.0) << "the staggered VLP-32C lasers should show their offsets";
}

TEST_F(sim_lidar_model, RingsAreSortedByElevationAndMatchTheCalibration) {
  const LidarConfig config = cleanConfig();
  const LidarModel model(config, caster_, -25.0);  // water far down: the lowest lasers reach the walls too
  io::LidarCloud cloud;
  model.scan(boat_, 1003.0, 4, cloud);
  std::map<int, std::pair<double, double>> range_of_ring;  // min, max elevation seen
  for (const auto& p : cloud) {
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    const double e = std::asin(p.z / r);
    auto [it, fresh] = range_of_ring.try_emplace(p.ring, e, e);
    it->second.first = std::min(it->second.first, e);
    it->second.second = std::max(it->second.second, e);
  }
  ASSERT_EQ(range_of_ring.size(), 32u);
  // The calibration's elevations, sorted: ring r is the r-th lowest laser.
  std::vector<double> calibration_deg;
  const std::regex vert(R"(vert_correction:\s*(-?[0-9.eE+-]+))");
  std::ifstream yaml(std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/params/VeloView-VLP-32C.yaml");
  ASSERT_TRUE(yaml) << "VLP-32C calibration not found";
  std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  for (std::sregex_iterator it(text.begin(), text.end(), vert), end; it != end; ++it)
    calibration_deg.push_back(std::stod((*it)[1]) / test::kDeg);
  ASSERT_EQ(calibration_deg.size(), 32u);
  std::sort(calibration_deg.begin(), calibration_deg.end());
  double previous = -M_PI;
  for (const auto& [ring, minmax] : range_of_ring) {
    EXPECT_LT(minmax.second - minmax.first, 1e-5) << "ring " << ring << " mixes elevations";
    EXPECT_GT(minmax.first, previous) << "ring " << ring << " is not above ring " << ring - 1;
    EXPECT_NEAR(minmax.first / test::kDeg, calibration_deg[static_cast<size_t>(ring)], 1e-3) << "ring " << ring;
    previous = minmax.second;
  }
}

// Elevations per laser id, read from a VeloView / ROS calibration YAML ("laser_id: N, ... vert_correction: R").
std::map<int, double> calibrationElevations_deg(const std::string& file) {
  std::ifstream yaml(std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/params/" + file);
  std::string text((std::istreambuf_iterator<char>(yaml)), std::istreambuf_iterator<char>());
  std::map<int, double> out;
  const std::regex entry(R"(laser_id:\s*([0-9]+)[^}]*vert_correction:\s*(-?[0-9.eE+-]+))");
  for (std::sregex_iterator it(text.begin(), text.end(), entry), end; it != end; ++it)
    out[std::stoi((*it)[1])] = std::stod((*it)[2]) / test::kDeg;
  return out;
}

TEST(sim_velodyne_beams, ElevationTablesEqualTheManufacturerCalibration) {
  for (const auto& [model, file, lasers] : {std::tuple{"VLP-32C", "VeloView-VLP-32C.yaml", 32},
                                            std::tuple{"VLP-16", "VLP16db.yaml", 16}}) {
    const std::map<int, double> calibration = calibrationElevations_deg(file);
    ASSERT_EQ(calibration.size(), static_cast<size_t>(lasers)) << file;
    const std::vector<LaserBeam> beams = velodyneBeams(model);
    ASSERT_EQ(beams.size(), static_cast<size_t>(lasers));
    for (const auto& [id, elevation_deg] : calibration) {
      EXPECT_NEAR(beams[static_cast<size_t>(id)].elevation_rad / test::kDeg, elevation_deg, 1e-3) << model << " laser " << id;
      int below = 0;
      for (const auto& [other, e] : calibration) below += e < elevation_deg ? 1 : 0;
      EXPECT_EQ(beams[static_cast<size_t>(id)].ring, below) << model << " laser " << id << ": ring = rank by elevation";
    }
  }
  EXPECT_CONTAINS(test::errorOf([] { velodyneBeams("HDL-64E"); }), "HDL-64E");
}

TEST_F(sim_lidar_model, SpikesAreCountedAndAreTheOutliers) {
  LidarConfig config = cleanConfig();
  config.spike_fraction = 0.05;
  const LidarModel model(config, caster_, 0.0);
  io::LidarCloud cloud;
  const ScanCounts counts = model.scan(boat_, 1007.0, 21, cloud);
  const double fraction = static_cast<double>(counts.spikes) / static_cast<double>(counts.rays);
  EXPECT_NEAR(fraction, 0.05, 0.01);
  size_t outliers = 0;
  for (const auto& c : check(config, 1007.0, cloud))
    if (!c.expected || std::abs(c.range - *c.expected) > 6 * config.range_noise_m) ++outliers;
  // Spikes land uniformly in [1, 100] m: only ~0.4% of them fall within 6 sigma of the true range.
  EXPECT_LE(outliers, counts.spikes);
  EXPECT_GE(static_cast<double>(outliers), 0.98 * static_cast<double>(counts.spikes));
  std::printf("spikes %zu of %zu rays (%.4f), outlier points %zu\n", counts.spikes, counts.rays, fraction, outliers);
}

TEST_F(sim_lidar_model, DropoutRemovesTheConfiguredFraction) {
  LidarConfig config = cleanConfig();
  const LidarModel clean(config, caster_, 0.0);
  config.dropout_fraction = 0.05;
  const LidarModel lossy(config, caster_, 0.0);
  io::LidarCloud a, b;
  clean.scan(boat_, 1008.0, 2, a);
  const ScanCounts counts = lossy.scan(boat_, 1008.0, 2, b);
  const double dropped = static_cast<double>(counts.dropped) / static_cast<double>(counts.dropped + counts.returns);
  EXPECT_NEAR(dropped, 0.05, 0.01);
  EXPECT_NEAR(static_cast<double>(b.size()) / static_cast<double>(a.size()), 0.95, 0.01);
  std::printf("dropped %.4f, kept %zu of %zu\n", dropped, b.size(), a.size());
}

TEST_F(sim_lidar_model, NoPointBeyondMaxRange) {
  LidarConfig config = cleanConfig();
  config.max_range_m = 50.0;  // the wall ahead (~95 m) is out of range; the side walls at grazing angles reach it
  const LidarModel model(config, caster_, 0.0);
  io::LidarCloud cloud;
  model.scan(boat_, 1002.0, 8, cloud);
  size_t far = 0;
  for (const auto& c : check(config, 1002.0, cloud)) {
    EXPECT_LE(c.range, config.max_range_m + 1e-4);
    if (!c.expected) {  // only a ray grazing the top edge or the water line may go either way
      const double z = c.origin.z() + c.range * c.direction.z();
      EXPECT_LT(std::min(std::abs(z - kTop_m), std::abs(z)), 0.05);
      continue;
    }
    EXPECT_LT(*c.expected, config.max_range_m + 6 * config.range_noise_m);
    far += c.range > 45.0 ? 1 : 0;
  }
  EXPECT_GT(far, 10u) << "the limit must actually be reached";
}

TEST_F(sim_lidar_model, WaterReturnsOnlyNearTheBoatAndOnTheWater) {
  const std::vector<Box> none;
  const RayCaster open(none, 0);
  LidarConfig config = cleanConfig();
  config.water_return_probability = 1.0;
  config.water_return_max_range_m = 12.0;
  io::LidarCloud cloud;
  {
    const LidarModel model(config, open, 0.0);
    const ScanCounts counts = model.scan(boat_, 1005.0, 3, cloud);
    ASSERT_GT(cloud.size(), 1000u);
    EXPECT_EQ(counts.water_returns, cloud.size());
    for (const auto& c : check(config, 1005.0, cloud)) {
      EXPECT_LT(c.range, config.water_return_max_range_m + 5 * config.range_noise_m);
      const double z = c.origin.z() + c.range * c.direction.z();
      EXPECT_NEAR(z, 0.0, 5 * config.range_noise_m) << "a water return must lie on the water surface";
    }
  }
  // Within 5 m only the -25 degree laser (1.8 m / sin 25 = 4.3 m) meets the water: one return per azimuth step.
  config.water_return_max_range_m = 5.0;
  const LidarModel model(config, open, 0.0);
  model.scan(boat_, 1005.0, 3, cloud);
  EXPECT_EQ(cloud.size(), model.stepsPerSweep());
  for (const auto& p : cloud) EXPECT_EQ(p.ring, 0);
}

// Water as it is: returns on the waves (their heights spread by the waves, not only by the range noise), fewer
// at grazing angles, none on a mirror-calm day.
TEST_F(sim_lidar_model, WaterReturnsLieOnTheWavesAreFewerAtGrazingAnglesAndSomeDaysNone) {
  const std::vector<Box> none;
  const RayCaster open(none, 0);
  LidarConfig config = cleanConfig();
  config.water_return_probability = 1.0;
  config.water_return_max_range_m = 12.0;
  const Eigen::Isometry3d mount = config.T_body_sensor.transform();
  const auto heights = [&](const LidarModel& model, io::LidarCloud& cloud) {
    model.scan(boat_, 1005.0, 3, cloud);
    std::vector<double> z;
    for (const auto& c : check(config, 1005.0, cloud)) z.push_back(c.origin.z() + c.range * c.direction.z());
    return z;
  };
  const auto stddev = [](const std::vector<double>& z) {
    double mean = 0.0, sum2 = 0.0;
    for (double v : z) mean += v / static_cast<double>(z.size());
    for (double v : z) sum2 += (v - mean) * (v - mean);
    return std::sqrt(sum2 / static_cast<double>(z.size()));
  };
  io::LidarCloud flat_cloud, wavy_cloud;
  const std::vector<double> flat = heights(LidarModel(config, open, WaterSurface{0.0, 0.0, true}, mount), flat_cloud);
  const WaterSurface waves{0.0, 0.4, true};
  const std::vector<double> wavy = heights(LidarModel(config, open, waves, mount), wavy_cloud);
  ASSERT_EQ(flat.size(), wavy.size()) << "the waves move the returns, they do not add or remove any";
  // Two trains of shares 0.6 and 0.4 of the half height: RMS 0.5 * 0.4 * sqrt((0.36 + 0.16) / 2) = 0.102 m.
  const double wave_rms = std::sqrt(std::pow(stddev(wavy), 2) - std::pow(stddev(flat), 2));
  std::printf("water return heights: flat %.3f m spread, waves 0.4 m high %.3f m (the waves' RMS: %.3f, expected 0.102)\n",
              stddev(flat), stddev(wavy), wave_rms);
  EXPECT_LT(stddev(flat), config.range_noise_m);  // the range noise, seen along steep rays
  EXPECT_NEAR(wave_rms, 0.102, 0.03);
  for (size_t i = 0; i < wavy_cloud.size(); i += 5) {
    const auto& p = wavy_cloud[i];
    const Eigen::Vector3d q = boat_.T_map_body(1005.0 + p.t) * mount * Eigen::Vector3d(p.x, p.y, p.z);
    EXPECT_NEAR(q.z(), waves.heightAt(q.head<2>(), 1005.0 + p.t), 5 * config.range_noise_m) << "on the wave under it";
    EXPECT_LE(std::abs(q.z()), 0.2 + 5 * config.range_noise_m) << "within half the wave height of the level";
  }

  // Grazing: the share of each ring's returns that remain is its steepness below the horizon over sin 30, squared.
  config.water_grazing_falloff = true;
  io::LidarCloud grazing_cloud;
  LidarModel(config, open, WaterSurface{0.0, 0.0, true}, mount).scan(boat_, 1005.0, 3, grazing_cloud);
  std::map<int, std::pair<double, double>> per_ring;  // ring -> (without falloff, with)
  for (const auto& p : flat_cloud) per_ring[p.ring].first += 1.0;
  for (const auto& p : grazing_cloud) per_ring[p.ring].second += 1.0;
  const LidarModel probe(config, open, 0.0);
  for (const auto& [ring, counts] : per_ring) {
    if (counts.first < 200.0) continue;
    double elevation_rad = 0.0;
    for (const auto& beam : probe.beams())
      if (beam.ring == ring) elevation_rad = beam.elevation_rad;
    const double steepness = std::min(1.0, std::abs(std::sin(elevation_rad)) / 0.5);
    std::printf("  ring %2d: %4.0f returns, with grazing falloff %4.0f (expected share %.2f)\n", ring, counts.first,
                counts.second, steepness * steepness);
    // The boat's roll and pitch (up to 2.6 deg) tilt each ring a little over the sweep.
    EXPECT_NEAR(counts.second / counts.first, steepness * steepness, 0.08) << "ring " << ring;
  }

  LidarModel(config, open, WaterSurface{0.0, 0.2, false}, mount).scan(boat_, 1005.0, 3, grazing_cloud);
  EXPECT_TRUE(grazing_cloud.empty()) << "a mirror-calm day returns nothing";
}

// A vessel overtaking the boat: its hull is where it is at each firing, and its track in the sweeps moves at
// its speed.
TEST_F(sim_lidar_model, AnOvertakingVesselIsSeenWhereItIsAtEachFiring) {
  World world;
  Reach reach;
  reach.name = "main";
  reach.centerline = Polyline::smoothThrough({{0.0, -100.0}, {0.0, 300.0}}, 1.0);
  reach.width_m.assign(reach.centerline.points().size(), 30.0);
  world.reaches.push_back(reach);
  VesselConfig overtaking;
  overtaking.reach = "main", overtaking.from_s_m = 90.0, overtaking.to_s_m = 390.0;  // from y = -10
  overtaking.speed_mps = 5.0, overtaking.lateral_m = -8.0;                           // x = +8, to the right
  const MovingVessels vessels(world, {overtaking}, boat_.startStamp(), 0.0);
  const std::vector<Box> none;
  const RayCaster open(none, 0);
  LidarConfig config = cleanConfig();
  LidarModel model(config, open, 0.0);
  model.setVessels(&vessels);
  // The bow: the hull's foremost points (its side is seen up to the bow whether the boat is ahead or behind).
  const auto track = [&](double stamp, Eigen::Vector3d& bow) {
    io::LidarCloud cloud;
    model.scan(boat_, stamp, 5, cloud);
    bow = Eigen::Vector3d::Constant(-1e9);
    for (const auto& c : check(config, stamp, cloud)) {
      const Eigen::Vector3d q = c.origin + c.range * c.direction;
      if (q.y() > bow.y()) bow = q;
    }
    for (const auto& p : cloud) {
      const Eigen::Vector3d q = boat_.T_map_body(stamp + p.t) * config.T_body_sensor.transform() * Eigen::Vector3d(p.x, p.y, p.z);
      EXPECT_LT(distanceToBoxSurface_m(vessels.hullAt(0, stamp + p.t), q), 5 * config.range_noise_m)
          << "on the hull where it was at the firing";
    }
    return cloud.size();
  };
  Eigen::Vector3d at_2s, at_6s;
  const size_t seen_2s = track(boat_.startStamp() + 2.0, at_2s), seen_6s = track(boat_.startStamp() + 6.0, at_6s);
  const double boat_advance_m = (boat_.T_map_body(boat_.startStamp() + 6.0).translation() -
                                 boat_.T_map_body(boat_.startStamp() + 2.0).translation()).y();
  std::printf("vessel: %zu and %zu returns; its bow seen at y %.2f and %.2f m: %.2f m in 4 s (vessel 20 m, boat "
              "%.2f m)\n", seen_2s, seen_6s, at_2s.y(), at_6s.y(), at_6s.y() - at_2s.y(), boat_advance_m);
  EXPECT_GT(seen_2s, 300u);
  EXPECT_GT(seen_6s, 300u);
  EXPECT_NEAR(at_2s.y(), -10.0 + 10.0 + 2.0 * 5.0, 0.2) << "the bow 10 m ahead of the hull's centre";
  EXPECT_NEAR(at_6s.y() - at_2s.y(), 20.0, 0.2);
}

// A canopy in front of a wall: about half the beams that reach it pass through its gaps to the wall behind.
TEST_F(sim_lidar_model, FoliageLetsPartOfTheBeamsThroughToTheWallBehind) {
  std::vector<Box> boxes = roomBoxes();
  // A canopy 2 m thick, 3-7 m from the sensor's side, between it and the x = +kSide_m wall.
  boxes.push_back(makeBox({4.0, 30.0, 3.0}, {1.0, 80.0, 6.0}, 0.0, SurfaceClass::kFoliage));
  const RayCaster caster(boxes, 0);
  LidarConfig config = cleanConfig();
  const LidarModel model(config, caster, -25.0);  // the water far down: every low beam meets the walls
  io::LidarCloud cloud;
  model.scan(boat_, 1005.0, 3, cloud);
  size_t on_canopy = 0, behind = 0;
  for (const auto& c : check(config, 1005.0, cloud)) {
    if (c.direction.x() < 0.3) continue;  // the beams towards the canopy side
    const Eigen::Vector3d q = c.origin + c.range * c.direction;
    if (q.z() < -9.0 || q.z() > 9.0) continue;  // under or over the canopy
    if (std::abs(q.x() - 3.0) < 0.2) ++on_canopy;
    if (std::abs(q.x() - kSide_m) < 0.2) ++behind;
  }
  std::printf("beams at the canopy: %zu stopped by it, %zu through to the wall behind\n", on_canopy, behind);
  ASSERT_GT(on_canopy + behind, 1000u);
  EXPECT_NEAR(static_cast<double>(behind) / static_cast<double>(on_canopy + behind), 0.5, 0.05);
}

// Weak returns: the far end wall (about 95 m) loses a share of its returns that the near side walls (10 m) do not.
TEST_F(sim_lidar_model, FarAndDarkReturnsAreLostMoreOften) {
  LidarConfig config = cleanConfig();
  const auto wallCounts = [&](double range_dropout) {
    config.range_dropout_fraction = range_dropout;
    const LidarModel model(config, caster_, -25.0);
    io::LidarCloud cloud;
    model.scan(boat_, 1005.0, 3, cloud);
    std::pair<double, double> near_far{0.0, 0.0};
    for (const auto& c : check(config, 1005.0, cloud)) {
      const Eigen::Vector3d q = c.origin + c.range * c.direction;
      if (std::abs(std::abs(q.x()) - kSide_m) < 0.2 && c.range < 15.0) near_far.first += 1.0;
      if (std::abs(q.y() - kAhead_m) < 0.2) near_far.second += 1.0;
    }
    return near_far;
  };
  const auto all = wallCounts(0.0), weak = wallCounts(1.0);
  // The end wall at ~95 m of 200, reflectance 0.3 x (0.3 + 0.7 cos): about a quarter to a third lost.
  const double far_kept = weak.second / all.second, near_kept = weak.first / all.first;
  std::printf("kept with weak-return loss: side walls within 15 m %.3f, end wall %.3f\n", near_kept, far_kept);
  ASSERT_GT(all.second, 1000.0);
  EXPECT_GT(near_kept, 0.98);
  EXPECT_GT(far_kept, 0.55);
  EXPECT_LT(far_kept, 0.85);
}

TEST_F(sim_lidar_model, EmptyWorldGivesAnEmptyCloud) {
  const std::vector<Box> none;
  const RayCaster open(none, 0);
  const LidarModel model(cleanConfig(), open, 0.0);
  io::LidarCloud cloud(100);  // stale content must go
  const ScanCounts counts = model.scan(boat_, 1001.0, 1, cloud);
  EXPECT_TRUE(cloud.empty());
  EXPECT_EQ(counts.returns, 0u);
  EXPECT_EQ(counts.rays, model.raysPerSweep());
  // The sensor's own firing: a sequence every 55.296 us, 1808 of them in a turn at 10 Hz.
  EXPECT_EQ(model.stepsPerSweep(), 1808u);
  EXPECT_EQ(model.raysPerSweep(), 32u * 1808u);
  LidarConfig stepped = cleanConfig();
  stepped.azimuth_step_deg = 0.2;  // an explicit step is honoured
  EXPECT_EQ(LidarModel(stepped, open, 0.0).stepsPerSweep(), 1800u);
}

}  // namespace
}  // namespace rivermap::sim
