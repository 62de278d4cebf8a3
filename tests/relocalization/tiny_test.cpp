// Navigation-pass scans of the tiny river (the other day: water 0.3 m higher, moored boats moved) against the
// map rivermap-map builds from the tiny survey with its true trajectory (tests/mapping's fixtures), from
// priors of both classes; priors 300 m off the map and "kidnapped" ones; the CLI on one scan.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <sstream>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "shared/io/lidar_pcd.hpp"
#include "tests/support/relocalization_data.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::relocalization {
namespace {

constexpr double kDeg = M_PI / 180.0;

Matrix6d covariance(double max_xy_m, double max_yaw_rad) {  // 3 sigma at the maximum, as bench_relocalization
  Matrix6d P = Matrix6d::Zero();
  const double s[6] = {max_xy_m / 3, max_xy_m / 3, 0.05 / 3, 0.5 * kDeg / 3, 0.5 * kDeg / 3, max_yaw_rad / 3};
  for (int a = 0; a < 6; ++a) P(a, a) = s[a] * s[a];
  return P;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& truth, double max_xy_m, double max_yaw_rad, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  const double direction = 2 * M_PI * unit(rng), distance = max_xy_m * unit(rng);
  Eigen::Isometry3d prior = truth;
  prior.translation() += Eigen::Vector3d(distance * std::cos(direction), distance * std::sin(direction), 0.05 * sym(rng));
  prior.linear() = (Eigen::AngleAxisd(max_yaw_rad * sym(rng), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.5 * kDeg * sym(rng), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(0.5 * kDeg * sym(rng), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix() *
                   truth.linear();
  return prior;
}

bool accurate(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Matrix3d R = estimate.linear() * truth.linear().transpose();
  return (estimate.translation() - truth.translation()).head<2>().norm() <= 0.05 && std::abs(std::atan2(R(1, 0), R(0, 0))) <= 0.2 * kDeg;
}

class relocalization_tiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tiles_ = new InMemoryTiles(InMemoryTiles::fromMapFolder(RIVERMAP_RELOCALIZATION_TINY_MAP, map_store::MapTileConfig{}));
    pass_ = new dataset::PassDataset(dataset::PassDataset::open(RIVERMAP_RELOCALIZATION_TINY_NAVIGATION));
    scans_ = new test::UploadedScans(*pass_);
  }
  static void TearDownTestSuite() { delete scans_, delete pass_, delete tiles_; }
  static InMemoryTiles* tiles_;
  static dataset::PassDataset* pass_;
  static test::UploadedScans* scans_;
};
InMemoryTiles* relocalization_tiny::tiles_ = nullptr;
dataset::PassDataset* relocalization_tiny::pass_ = nullptr;
test::UploadedScans* relocalization_tiny::scans_ = nullptr;

// Measured with bench_relocalization on every 5th sweep of this pass (190 scans, seed 2026; docs/relocalization.md):
// 94.7 % success from 2 m / 10 deg, 93.7 % from 10 m / 30 deg, no wrong answer reported ok; the refusals are
// "degenerate" along the banks of the open stretches. Here every 20th sweep (48 scans) with another seed: a
// bound of 85 % sits about 2.5 binomial sigmas below the measured rate; a wrong ok fails the test outright.
TEST_F(relocalization_tiny, NavigationScansFromBothPriorClasses) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  std::mt19937_64 rng(7);
  const auto& truth = scans_->truth();
  for (const auto& [max_xy, max_yaw] : {std::pair{2.0, 10.0 * kDeg}, std::pair{10.0, 30.0 * kDeg}}) {
    int cases = 0, ok = 0, success = 0;
    for (std::size_t i = 0; i < truth.size(); i += 20) {
      RelocalizationRequest request;
      request.scan_sensor = scans_->scan(i);
      request.T_map_sensor_prior = perturbed(truth[i].T_map_frame, max_xy, max_yaw, rng);
      request.prior_covariance = covariance(max_xy, max_yaw);
      const auto result = relocalizer.relocalize(request);
      ++cases;
      if (result.status != RelocalizationStatus::kOk) continue;
      ++ok;
      const bool good = accurate(result.T_map_sensor, truth[i].T_map_frame);
      success += good ? 1 : 0;
      EXPECT_TRUE(good) << "sweep " << i << " reported ok " << (result.T_map_sensor.translation() - truth[i].T_map_frame.translation()).norm()
                        << " m from the truth: " << result.reason;
    }
    EXPECT_GE(cases, 45);
    EXPECT_GE(success, static_cast<int>(0.85 * cases)) << max_xy << " m / " << max_yaw / kDeg << " deg: " << success << " of " << cases;
    std::printf("prior %.0f m / %.0f deg: %d of %d ok, %d within 5 cm / 0.2 deg\n", max_xy, max_yaw / kDeg, ok, cases, success);
  }
}

// Priors 300 m west of every tile come back no_map; priors at another scan's pose 150 m or more away (on the
// map, class B window) never come back ok.
TEST_F(relocalization_tiny, OffTheMapAndKidnappedPriorsAreNeverOk) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  std::mt19937_64 rng(11);
  const auto& truth = scans_->truth();
  double west = 1e9;
  for (const auto& [key, tile] : tiles_->tiles()) west = std::min(west, tile->lowerLeft_m().x());
  for (std::size_t i = 0; i < truth.size(); i += 95) {
    RelocalizationRequest request;
    request.scan_sensor = scans_->scan(i);
    request.T_map_sensor_prior = truth[i].T_map_frame;
    request.T_map_sensor_prior.translation().x() = west - 300.0;
    request.prior_covariance = covariance(10.0, 30.0 * kDeg);
    const auto result = relocalizer.relocalize(request);
    EXPECT_EQ(result.status, RelocalizationStatus::kNoMap) << result.reason;
  }
  int kidnapped = 0;
  for (std::size_t i = 0; i < truth.size(); i += 60) {
    for (std::size_t j = 0; j < truth.size(); j += 37) {
      if ((truth[j].T_map_frame.translation() - truth[i].T_map_frame.translation()).head<2>().norm() < 150.0) continue;
      RelocalizationRequest request;
      request.scan_sensor = scans_->scan(i);
      request.T_map_sensor_prior = perturbed(truth[j].T_map_frame, 10.0, 30.0 * kDeg, rng);
      request.prior_covariance = covariance(10.0, 30.0 * kDeg);
      const auto result = relocalizer.relocalize(request);
      EXPECT_NE(result.status, RelocalizationStatus::kOk) << "scan " << i << " at the pose of " << j << ": " << result.reason;
      ++kidnapped;
      break;
    }
  }
  EXPECT_GE(kidnapped, 8);
}

std::string run(const std::string& command, int& exit_code) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  char buffer[512];
  while (pipe && fgets(buffer, sizeof(buffer), pipe)) output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

// rivermap-relocalize on one uploaded scan written as a PCD: ok near the truth from a 1.5 m / 8 deg prior
// (exit 0), no_map 300 m away (exit 4).
TEST_F(relocalization_tiny, CommandLineOnOneScan) {
  const std::size_t i = 400;
  const auto points = scans_->scan(i);
  io::LidarCloud cloud;
  for (const auto& p : points) {
    io::LidarPoint q;
    q.x = static_cast<float>(p.x()), q.y = static_cast<float>(p.y()), q.z = static_cast<float>(p.z());
    cloud.push_back(q);
  }
  const std::string pcd = ::testing::TempDir() + "rivermap_relocalization_scan_400.pcd";
  io::writeLidarPcd(pcd, cloud);
  const Eigen::Isometry3d& T = scans_->truth()[i].T_map_frame;
  const Eigen::Matrix3d R = T.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0)) / kDeg, pitch = std::asin(-R(2, 0)) / kDeg, roll = std::atan2(R(2, 1), R(2, 2)) / kDeg;
  const auto command = [&](double dx, double dy) {
    std::ostringstream c;
    c.precision(10);
    c << RIVERMAP_BIN_DIR << "/rivermap-relocalize " << RIVERMAP_RELOCALIZATION_TINY_MAP << " " << pcd << " --prior "
      << T.translation().x() + dx << " " << T.translation().y() + dy << " " << T.translation().z() << " " << roll << " " << pitch << " "
      << yaw + 8.0 << " --sigma 0.6 0.6 0.02 0.2 0.2 3";
    return c.str();
  };
  int code = -1;
  const std::string ok = run(command(1.2, -0.9), code);
  EXPECT_EQ(code, 0) << ok;
  EXPECT_CONTAINS(ok, "status ok: matched");
  EXPECT_CONTAINS(ok, "timings_ms coarse");
  double x = 0, y = 0;
  const auto at = ok.find("T_map_sensor xyz_m ");
  ASSERT_NE(at, std::string::npos) << ok;
  std::istringstream(ok.substr(at + 19)) >> x >> y;
  EXPECT_NEAR(x, T.translation().x(), 0.05) << ok;
  EXPECT_NEAR(y, T.translation().y(), 0.05) << ok;
  const std::string far = run(command(-300.0 - T.translation().x(), 0.0), code);
  EXPECT_EQ(code, 4) << far;
  EXPECT_CONTAINS(far, "status no_map: no map tile");
}

}  // namespace
}  // namespace rivermap::relocalization
