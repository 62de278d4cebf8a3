// One short pass generation (tiny survey, 3 s, LiDAR on) read back through the dataset reader, the PCD, NMEA,
// TUM and CSV readers; and failures that must leave no partial folder.
#include "shared/sim/pass_generator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "shared/dataset/pass_dataset.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace rivermap::sim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> entriesWith(const fs::path& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(part) != std::string::npos) out.push_back(e.path().string());
  return out;
}

class sim_pass_generator : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("rivermap_sim_pass_generator_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    scenario_ = new ScenarioConfig(loadScenario("tiny"));
    world_ = new World(buildWorld(*scenario_));
    writeWorldJson(root_ / "world.json", *world_, {"survey", "navigation"});
    GenerateOptions options;
    options.max_duration_s = 3.0;
    options.threads = 2;
    summary_ = new PassSummary(generatePass(*scenario_, *world_, 0, root_, options));
    // The same pass on the wire: each LiDAR as its capture, in a folder of its own.
    fs::create_directories(root_ / "capture");
    writeWorldJson(root_ / "capture" / "world.json", *world_, {"survey", "navigation"});
    options.lidar_format = LidarFormat::kCapture;
    generatePass(*scenario_, *world_, 0, root_ / "capture", options);
  }
  static void TearDownTestSuite() {
    fs::remove_all(root_);
    delete summary_;
    delete world_;
    delete scenario_;
  }
  static fs::path pass() { return root_ / "survey"; }
  static double start() { return parseUtc(scenario_->passes[0].start_utc, "test"); }

  static inline fs::path root_;
  static inline ScenarioConfig* scenario_ = nullptr;
  static inline World* world_ = nullptr;
  static inline PassSummary* summary_ = nullptr;
};

TEST_F(sim_pass_generator, FolderIsCompleteAndNoPartialFolderRemains) {
  EXPECT_TRUE(entriesWith(root_, ".partial-").empty());
  EXPECT_EQ(summary_->folder, pass());
  const dataset::PassDataset d = dataset::PassDataset::open(pass());
  const dataset::PassManifest& m = d.manifest();
  EXPECT_EQ(m.scenario, "tiny");
  EXPECT_EQ(m.pass, "survey");
  EXPECT_EQ(m.direction, "upstream");
  EXPECT_DOUBLE_EQ(m.start_stamp_s, start());
  EXPECT_NEAR(m.end_stamp_s, start() + 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(m.water_level_m, 0.0);
  ASSERT_EQ(m.lidars.size(), 2u);
  EXPECT_NEAR((m.lidars[0].T_body_sensor.translation() - Eigen::Vector3d(0, 0, 1.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((m.leverArmAntennaToLidar_m("vlp16") - Eigen::Vector3d(1.4, -0.3, -0.8)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(summary_->duration_s, 3.0, 1e-6);
  EXPECT_NEAR(summary_->distance_m, 3.0 * 2.57, 0.5);  // ~5 kn
}

TEST_F(sim_pass_generator, FramesMatchTheirIndexAndTheSensor) {
  const dataset::PassDataset d = dataset::PassDataset::open(pass());
  for (const auto& [name, rings] : {std::pair{std::string("vlp32c"), 32}, std::pair{std::string("vlp16"), 16}}) {
    const auto& frames = d.frames(name);
    ASSERT_EQ(frames.size(), 30u) << name << ": 3 s at 10 Hz";
    size_t pcd_files = 0;
    for (const auto& e : fs::directory_iterator(pass() / d.manifest().lidar(name).frames_dir))
      pcd_files += e.path().extension() == ".pcd" ? 1 : 0;
    EXPECT_EQ(pcd_files, frames.size()) << name;
    io::LidarCloud cloud;
    for (size_t i = 0; i < frames.size(); ++i) {
      EXPECT_NEAR(frames[i].stamp_s, start() + 0.1 * static_cast<double>(i), 1e-6);
      d.loadFrame(name, i, cloud);
      ASSERT_EQ(cloud.size(), frames[i].points) << name << " frame " << i;
      ASSERT_GT(cloud.size(), 1000u);
      for (const auto& p : cloud) {
        ASSERT_LT(p.ring, rings);
        ASSERT_GE(p.t, 0.0f);
        ASSERT_LT(p.t, 0.1f);
      }
    }
    const Trajectory gt = d.lidarGroundTruth(name);
    ASSERT_EQ(gt.size(), frames.size());
    for (size_t i = 0; i < gt.size(); ++i) EXPECT_NEAR(gt[i].stamp_s, frames[i].stamp_s, 1e-6);
  }
}

// The capture decodes (shared/velodyne, through the dataset reader) to the sweeps the PCD pass holds: the same
// returns, within the packets' distance unit (2 mm VLP-16, 4 mm VLP-32C) and the 0.01 deg azimuths.
TEST_F(sim_pass_generator, ACaptureDecodesToTheSameSweeps) {
  const dataset::PassDataset pcd = dataset::PassDataset::open(pass());
  const dataset::PassDataset capture = dataset::PassDataset::open(root_ / "capture" / "survey");
  for (const std::string name : {"vlp32c", "vlp16"}) {
    ASSERT_TRUE(capture.isCapture(name));
    const auto& entry = capture.manifest().lidar(name);
    EXPECT_EQ(entry.data_port, name == "vlp32c" ? 2368 : 2370);
    const std::uintmax_t pcd_bytes = [&] {
      std::uintmax_t n = 0;
      for (const auto& e : fs::directory_iterator(pass() / pcd.manifest().lidar(name).frames_dir)) n += e.file_size();
      return n;
    }();
    EXPECT_LT(fs::file_size(root_ / "capture" / "survey" / entry.capture), pcd_bytes / 2) << name;  // 0.21, 0.37
    ASSERT_EQ(capture.frames(name).size(), pcd.frames(name).size());
    io::LidarCloud a, b;
    double worst_m = 0.0, sum_m = 0.0;
    std::size_t compared = 0;
    for (std::size_t i = 0; i < pcd.frames(name).size(); ++i) {  // every sweep, the first and the last included
      pcd.loadFrame(name, i, a);
      capture.loadFrame(name, i, b);
      ASSERT_EQ(a.size(), b.size()) << name << " frame " << i;
      // Both keep the firing order, but two VLP-32C lasers fire at once: pair by ring, then time (packet stamps
      // are whole microseconds).
      auto order = [](const io::LidarPoint& p, const io::LidarPoint& q) { return std::pair{p.ring, p.t} < std::pair{q.ring, q.t}; };
      std::sort(a.begin(), a.end(), order);
      std::sort(b.begin(), b.end(), order);
      for (std::size_t k = 0; k < a.size(); ++k) {
        ASSERT_EQ(a[k].ring, b[k].ring) << name << " frame " << i << " point " << k;
        ASSERT_NEAR(a[k].t, b[k].t, 3e-6) << name << " frame " << i << " point " << k;
        const double d = Eigen::Vector3d(a[k].x - b[k].x, a[k].y - b[k].y, a[k].z - b[k].z).norm();
        worst_m = std::max(worst_m, d);
        sum_m += d;
        ++compared;
      }
    }
    std::printf("%s: %zu points, mean %.4f m, worst %.4f m apart\n", name.c_str(), compared, sum_m / compared, worst_m);
    EXPECT_LT(sum_m / static_cast<double>(compared), 0.003) << name;
    EXPECT_LT(worst_m, 0.03) << name;  // 0.01 deg at 150 m, and the distance unit
  }
}

TEST_F(sim_pass_generator, PointsLieOnTheTrueSurfaces) {
  // Each point, moved into the map with the body ground truth at its own firing time, should lie on a box of
  // the survey pass or on the water.
  const dataset::PassDataset d = dataset::PassDataset::open(pass());
  const Trajectory body = io::readTum(pass() / d.manifest().body_ground_truth);
  ASSERT_GT(body.size(), 290u);
  const auto bodyAt = [&](double t) {
    size_t i = 0;
    while (i + 2 < body.size() && body[i + 1].stamp_s <= t) ++i;
    const double u = (t - body[i].stamp_s) / (body[i + 1].stamp_s - body[i].stamp_s);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = (1 - u) * body[i].T_map_frame.translation() + u * body[i + 1].T_map_frame.translation();
    T.linear() = Eigen::Quaterniond(body[i].T_map_frame.linear())
                     .slerp(u, Eigen::Quaterniond(body[i + 1].T_map_frame.linear()))
                     .toRotationMatrix();
    return T;
  };
  std::vector<Box> boxes;
  for (const auto& b : world_->boxes)
    if (b.passes & 1u) boxes.push_back(b);
  for (const std::string name : {"vlp32c", "vlp16"}) {
    const Eigen::Isometry3d T_body_sensor = d.manifest().lidar(name).T_body_sensor;
    io::LidarCloud cloud;
    size_t near = 0, total = 0;
    for (size_t frame : {0u, 29u}) {
      d.loadFrame(name, frame, cloud);
      const double stamp = d.frames(name)[frame].stamp_s;
      for (size_t k = 0; k < cloud.size(); k += 15) {
        const auto& p = cloud[k];
        const Eigen::Vector3d q = bodyAt(stamp + p.t) * T_body_sensor * Eigen::Vector3d(p.x, p.y, p.z);
        double best = std::abs(q.z() - d.manifest().water_level_m);
        for (const auto& b : boxes) best = std::min(best, distanceToBoxSurface_m(b, q));
        near += best < 0.15 ? 1 : 0;
        ++total;
      }
    }
    const double fraction = static_cast<double>(near) / static_cast<double>(total);
    std::printf("%s: %.4f of %zu sampled points within 0.15 m of a true surface\n", name.c_str(), fraction, total);
    EXPECT_GT(fraction, 0.95) << name;  // the rest: mixed pixels at edges, spikes
  }
}

TEST_F(sim_pass_generator, NmeaReadBackMatchesTheTruthFiles) {
  const dataset::PassDataset d = dataset::PassDataset::open(pass());
  const std::vector<nmea::GnssFix> fixes = nmea::readNmeaLog(pass() / d.manifest().gnss.log);
  const Trajectory antenna = io::readTum(pass() / d.manifest().gnss.ground_truth);
  const auto epochs = test::readLines((pass() / d.manifest().gnss_truth).string(), true);
  ASSERT_EQ(fixes.size(), 16u) << "epochs at 0, 0.2, ..., 3.0 s";
  ASSERT_EQ(antenna.size(), fixes.size());
  ASSERT_EQ(epochs.size(), fixes.size());
  const geo::MapProjection projection(d.manifest().projection);
  size_t with_position = 0;
  for (size_t i = 0; i < fixes.size(); ++i) {
    const auto f = test::splitCsv(epochs[i]);
    ASSERT_EQ(f.size(), 8u);
    EXPECT_NEAR(fixes[i].stamp_s, start() + 0.2 * static_cast<double>(i), 1e-3);
    EXPECT_NEAR(std::stod(f[0]), fixes[i].stamp_s, 1e-3);
    EXPECT_NEAR(antenna[i].stamp_s, fixes[i].stamp_s, 1e-6);
    EXPECT_EQ(std::string(nmea::toString(fixes[i].kind)), f[1]) << "epoch " << i;
    if (!fixes[i].hasPosition()) continue;
    ++with_position;
    const Eigen::Vector3d reported =
        projection.toMap({fixes[i].latitude_deg, fixes[i].longitude_deg, fixes[i].altitudeEllipsoidal_m()});
    const Eigen::Vector3d expected =
        antenna[i].T_map_frame.translation() + Eigen::Vector3d(std::stod(f[5]), std::stod(f[6]), std::stod(f[7]));
    EXPECT_LT((reported - expected).head<2>().norm(), 1e-3) << "epoch " << i;
    EXPECT_NEAR(reported.z(), expected.z(), 1e-3) << "epoch " << i;
  }
  EXPECT_EQ(with_position, fixes.size()) << "the first 3 s of the tiny survey are under open sky";
}

TEST_F(sim_pass_generator, LabelsCoverTheFrameStamps) {
  const dataset::PassDataset d = dataset::PassDataset::open(pass());
  const auto labels = d.labels();
  const auto& frames = d.frames("vlp32c");
  ASSERT_EQ(labels.size(), frames.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    EXPECT_NEAR(labels[i].stamp_s, frames[i].stamp_s, 1e-6);
    EXPECT_EQ(labels[i].cover, CoverKind::kOpenSky);  // s = 372..364 m: no deck
  }
}

TEST_F(sim_pass_generator, FailureLeavesNoPartialFolder) {
  const fs::path out = root_ / "failing";
  fs::create_directories(out);
  {
    ScenarioConfig broken = *scenario_;
    broken.passes[0].route[0].from_s_m = 5000.0;  // beyond the reach's end: fails after the partial folder exists
    GenerateOptions options;
    options.write_lidar = false;
    EXPECT_CONTAINS(test::errorOf([&] { generatePass(broken, *world_, 0, out, options); }), "leaves the reach");
  }
  {
    ScenarioConfig broken = *scenario_;
    broken.lidars[1].model = "HDL-64E";  // fails late: after the GNSS files, ground truth and the first LiDAR
    GenerateOptions options;
    options.max_duration_s = 0.5;
    EXPECT_CONTAINS(test::errorOf([&] { generatePass(broken, *world_, 0, out, options); }), "HDL-64E");
  }
  EXPECT_TRUE(fs::is_empty(out)) << (fs::is_empty(out) ? "" : fs::directory_iterator(out)->path().string());
}

// A LiDAR mounted off its configured mount (mounting_error_deg / _m): the manifest keeps the configured mount,
// the ground truth is the true sensor, and the points lie on the true surfaces only through the true mount.
using sim_mounting_error = ::rivermap::test::TempDirTest;

TEST_F(sim_mounting_error, PointsLieOnTheSurfacesThroughTheTrueMountNotTheConfiguredOne) {
  ScenarioConfig scenario = loadScenario("tiny");
  scenario.lidars.resize(1);  // the VLP-32C
  scenario.lidars[0].mounting_error_deg = 1.0, scenario.lidars[0].mounting_error_m = 0.05;
  const World world = buildWorld(scenario);
  GenerateOptions options;
  options.max_duration_s = 1.0;
  fs::create_directories(path("out"));
  writeWorldJson(path("out") / "world.json", world, {"survey", "navigation"});
  generatePass(scenario, world, 0, path("out"), options);
  const dataset::PassDataset d = dataset::PassDataset::open(path("out") / "survey");
  const Trajectory body = io::readTum(path("out") / "survey" / d.manifest().body_ground_truth);
  const Trajectory sensor = io::readTum(path("out") / "survey" / d.manifest().lidar("vlp32c").ground_truth);
  const Eigen::Isometry3d configured = scenario.lidars[0].T_body_sensor.transform();
  EXPECT_TRUE(d.manifest().lidar("vlp32c").T_body_sensor.isApprox(configured, 1e-9)) << "the manifest: as configured";
  // The true mount, measured from the ground truth files (both sampled at the first sweep's stamp).
  ASSERT_NEAR(sensor[0].stamp_s, body[0].stamp_s, 1e-6);
  const Eigen::Isometry3d measured = body[0].T_map_frame.inverse() * sensor[0].T_map_frame;
  const Eigen::Isometry3d error = configured.inverse() * measured;
  EXPECT_NEAR(Eigen::AngleAxisd(error.linear()).angle() * 180.0 / M_PI, 1.0, 2e-3);
  EXPECT_NEAR(error.translation().norm(), 0.05, 2e-4);

  std::vector<Box> boxes;
  for (const auto& b : world.boxes)
    if (b.passes & 1u) boxes.push_back(b);
  io::LidarCloud cloud;
  d.loadFrame("vlp32c", 5, cloud);
  const double stamp = d.frames("vlp32c")[5].stamp_s;
  size_t i = 0;
  while (i + 2 < body.size() && body[i + 1].stamp_s <= stamp) ++i;  // the body at the sweep (10 ms steps)
  const auto medianDistance = [&](const Eigen::Isometry3d& T_body_sensor) {
    std::vector<double> distance;
    for (size_t k = 0; k < cloud.size(); k += 7) {
      const auto& p = cloud[k];
      const size_t j = std::min(body.size() - 1, i + static_cast<size_t>(std::lround(p.t / 0.01)));
      const Eigen::Vector3d q = body[j].T_map_frame * T_body_sensor * Eigen::Vector3d(p.x, p.y, p.z);
      double best = std::abs(q.z() - d.manifest().water_level_m);
      for (const auto& b : boxes) best = std::min(best, distanceToBoxSurface_m(b, q));
      distance.push_back(best);
    }
    std::nth_element(distance.begin(), distance.begin() + distance.size() / 2, distance.end());
    return distance[distance.size() / 2];
  };
  const double through_true = medianDistance(measured), through_configured = medianDistance(configured);
  std::printf("median distance to the true surfaces: through the true mount %.3f m, the configured %.3f m\n",
              through_true, through_configured);
  EXPECT_LT(through_true, 0.04);  // range noise 3 cm, the body pose within 5 ms
  EXPECT_GT(through_configured, 2.0 * through_true);
}

}  // namespace
}  // namespace rivermap::sim
