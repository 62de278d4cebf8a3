// The relocalizer on the synthetic river (truth known by construction): recovery from priors of both
// classes, refusal in a monotonous corridor, no_map away from the tiles, and bad input (empty scans, NaN
// points, a prior without a usable covariance or at the wrong height); the same answers through the
// RelocalizationMethod interface.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <random>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/relocalization_method.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "tests/relocalization/synthetic_river.hpp"
#include "tests/support/synthetic_scene.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::relocalization {
namespace {

using test::kDeg;

Matrix6d covariance(double sigma_xy_m, double sigma_yaw_rad) {
  Matrix6d P = Matrix6d::Zero();
  const double s[6] = {sigma_xy_m, sigma_xy_m, 0.02, 0.003, 0.003, sigma_yaw_rad};
  for (int a = 0; a < 6; ++a) P(a, a) = s[a] * s[a];
  return P;
}

// The true pose moved by `distance` in a random direction and turned by `yaw` (both signs drawn).
Eigen::Isometry3d perturbed(const Eigen::Isometry3d& truth, double distance, double yaw, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double direction = 2 * M_PI * unit(rng), sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  Eigen::Isometry3d prior = truth;
  prior.translation() += Eigen::Vector3d(distance * std::cos(direction), distance * std::sin(direction), 0.01);
  prior.linear() = Eigen::AngleAxisd(sign * yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth.linear();
  return prior;
}

class relocalization_synthetic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    river_ = new test::River(test::makeRiver(true));
    tiles_ = new InMemoryTiles(InMemoryTiles::fromPoints(test::riverMap(*river_), test::riverGeometry(), map_store::MapTileConfig{}));
    corridor_ = new test::River(test::makeRiver(false));
    corridor_tiles_ =
        new InMemoryTiles(InMemoryTiles::fromPoints(test::riverMap(*corridor_), test::riverGeometry(), map_store::MapTileConfig{}));
  }
  static void TearDownTestSuite() {
    delete river_, delete tiles_, delete corridor_, delete corridor_tiles_;
  }
  static RelocalizationRequest request(const test::River& river, const Eigen::Isometry3d& truth, const Eigen::Isometry3d& prior,
                                       const Matrix6d& P, std::uint32_t seed) {
    RelocalizationRequest r;
    r.scan_sensor = test::riverScan(river, truth, seed);
    r.T_map_sensor_prior = prior;
    r.prior_covariance = P;
    r.stamp_s = 1700000000.0 + seed;
    return r;
  }
  static double yawError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    const Eigen::Matrix3d R = a.linear() * b.linear().transpose();
    return std::abs(std::atan2(R(1, 0), R(0, 0)));
  }

  static test::River* river_;
  static InMemoryTiles* tiles_;
  static test::River* corridor_;
  static InMemoryTiles* corridor_tiles_;
};
test::River* relocalization_synthetic::river_ = nullptr;
InMemoryTiles* relocalization_synthetic::tiles_ = nullptr;
test::River* relocalization_synthetic::corridor_ = nullptr;
InMemoryTiles* relocalization_synthetic::corridor_tiles_ = nullptr;

// Class A (2 m / 10 deg, 3 sigma) and class B (10 m / 30 deg) from six poses along the river, both headings.
// Every ok answer within 3 cm / 0.1 deg; at most two of the 24 refused (the evidence rule is conservative:
// a stretch with few buttresses in view can come back degenerate, never wrong).
TEST_F(relocalization_synthetic, RecoversThePoseFromBothPriorClasses) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  std::mt19937 rng(17);
  int cases = 0, ok = 0;
  for (const double x : {20.0, 45.0, 60.0, 85.0, 105.0, 130.0}) {
    for (const double heading : {0.0, 180.0}) {
      const Eigen::Isometry3d truth = test::pose(x, 23.0, 2.0, 0.4 * kDeg, -0.3 * kDeg, (heading + 4.0) * kDeg);
      for (const auto& [distance, yaw] : {std::pair{2.0, 10.0 * kDeg}, std::pair{10.0, 30.0 * kDeg}}) {
        const Eigen::Isometry3d prior = perturbed(truth, distance, yaw, rng);
        const auto result = relocalizer.relocalize(request(*river_, truth, prior, covariance(distance / 3, yaw / 3), 100 + cases));
        ++cases;
        EXPECT_TRUE(result.coarse_used);
        EXPECT_GT(result.timings.total_ms, 0.0);
        EXPECT_GE(result.timings.total_ms, result.timings.coarse_ms + result.timings.fine_ms - 1e-6);
        if (result.status != RelocalizationStatus::kOk) {
          EXPECT_EQ(result.status, RelocalizationStatus::kDegenerate) << "x " << x << " heading " << heading << ": " << result.reason;
          // Degenerate: some horizontal direction is left to the boat (sigma of metres along it).
          const Eigen::Matrix2d horizontal = result.covariance.topLeftCorner<2, 2>();
          EXPECT_GT(std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(horizontal).eigenvalues().maxCoeff()), 1.0) << result.reason;
          continue;
        }
        ++ok;
        EXPECT_LT((result.T_map_sensor.translation() - truth.translation()).head<2>().norm(), 0.03) << result.reason;
        EXPECT_LT(yawError(result.T_map_sensor, truth), 0.1 * kDeg);
        EXPECT_GT(result.inlier_ratio, 0.8);
        EXPECT_LT(result.fitness_m, 0.04);
        EXPECT_LT(std::sqrt(result.covariance(0, 0)), 0.05);
      }
    }
  }
  EXPECT_GE(ok, cases - 2) << ok << " of " << cases << " ok";
}

// A prior within the fine stage's capture range skips the coarse search.
TEST_F(relocalization_synthetic, AGoodPriorGoesStraightToTheFineStage) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  const Eigen::Isometry3d truth = test::pose(75.0, 26.0, 2.0, 0, 0, 2.0 * kDeg);
  Eigen::Isometry3d prior = truth;
  prior.translation() += Eigen::Vector3d(0.06, -0.05, 0.0);
  const auto result = relocalizer.relocalize(request(*river_, truth, prior, covariance(0.05, 0.2 * kDeg), 7));
  EXPECT_EQ(result.status, RelocalizationStatus::kOk) << result.reason;
  EXPECT_FALSE(result.coarse_used);
  EXPECT_LT((result.T_map_sensor.translation() - truth.translation()).head<2>().norm(), 0.03);
}

// Through the RelocalizationMethod interface the Relocalizer answers as when called directly, to the bit, and
// a Relocalizer that has served other requests before (reused buffers) answers the same again.
TEST_F(relocalization_synthetic, TheInterfaceAndReusedBuffersChangeNothing) {
  Relocalizer direct(*tiles_, RelocalizerConfig{}), used(*tiles_, RelocalizerConfig{});
  RelocalizationMethod& method = used;
  EXPECT_STREQ(method.name(), "rivermap");
  const Eigen::Isometry3d truth = test::pose(60.0, 23.0, 2.0, 0.4 * kDeg, -0.3 * kDeg, 184.0 * kDeg);
  std::mt19937 rng(5);
  const RelocalizationRequest other = request(*river_, truth, perturbed(truth, 10.0, 30.0 * kDeg, rng), covariance(3.3, 10.0 * kDeg), 3);
  const RelocalizationRequest asked = request(*river_, truth, perturbed(truth, 2.0, 10.0 * kDeg, rng), covariance(0.67, 3.3 * kDeg), 4);
  method.relocalize(other);
  const RelocalizationResult a = direct.relocalize(asked), b = method.relocalize(asked);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_TRUE(a.T_map_sensor.matrix() == b.T_map_sensor.matrix());
  EXPECT_TRUE(a.covariance == b.covariance);
  EXPECT_EQ(a.fitness_m, b.fitness_m);
  EXPECT_EQ(a.cost, b.cost);
  EXPECT_EQ(a.evidence, b.evidence);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.icp_iterations, b.icp_iterations);
  EXPECT_EQ(a.coarse_nodes, b.coarse_nodes);
}

// Bare walls: the along-bank position is not in the scan. Never ok (with a pose that would be wrong).
TEST_F(relocalization_synthetic, AMonotonousCorridorIsNeverOk) {
  Relocalizer relocalizer(*corridor_tiles_, RelocalizerConfig{});
  std::mt19937 rng(23);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Isometry3d truth = test::pose(40.0 + 9.0 * k, 25.0, 2.0, 0, 0, (k % 2 ? 180.0 : 0.0) * kDeg);
    const double distance = k < 4 ? 2.0 : 10.0, yaw = (k < 4 ? 10.0 : 30.0) * kDeg;
    const auto result = relocalizer.relocalize(request(*corridor_, truth, perturbed(truth, distance, yaw, rng),
                                                       covariance(distance / 3, yaw / 3), 300 + k));
    EXPECT_NE(result.status, RelocalizationStatus::kOk) << "case " << k << ": " << result.reason;
    EXPECT_TRUE(result.status == RelocalizationStatus::kDegenerate || result.status == RelocalizationStatus::kFailed) << result.reason;
    // A degenerate answer carries no information along the corridor (map x): the boat keeps its own there.
    if (result.status == RelocalizationStatus::kDegenerate) {
      EXPECT_GT(std::sqrt(result.covariance(0, 0)), 1.0) << "case " << k << ": " << result.reason;
    }
  }
}

// The same corridor from a prior good enough to skip the coarse search: the fine stage converges, the
// answer is right across the corridor and says so, and along it carries metres of sigma (not the normal
// equations' confident centimetres), so the boat keeps its own along-bank position.
TEST_F(relocalization_synthetic, ACorridorFromAGoodPriorIsDegenerateAlongIt) {
  Relocalizer relocalizer(*corridor_tiles_, RelocalizerConfig{});
  for (int k = 0; k < 4; ++k) {
    const Eigen::Isometry3d truth = test::pose(45.0 + 20.0 * k, 25.0, 2.0, 0, 0, (k % 2 ? 180.0 : 0.0) * kDeg);
    Eigen::Isometry3d prior = truth;
    prior.translation() += Eigen::Vector3d(0.04, -0.04, 0.0);
    const auto result = relocalizer.relocalize(request(*corridor_, truth, prior, covariance(0.05, 0.2 * kDeg), 400 + k));
    ASSERT_EQ(result.status, RelocalizationStatus::kDegenerate) << "case " << k << ": " << result.reason;
    EXPECT_FALSE(result.coarse_used) << result.reason;
    EXPECT_CONTAINS(result.reason, "degenerate");
    EXPECT_GT(std::sqrt(result.covariance(0, 0)), 1.0) << "case " << k << ": " << result.reason;
    EXPECT_LT(std::sqrt(result.covariance(1, 1)), 0.1) << "case " << k << ": across the corridor the scan sees the walls";
    EXPECT_LT(std::abs(result.T_map_sensor.translation().y() - truth.translation().y()), 0.03) << result.reason;
  }
}

TEST_F(relocalization_synthetic, FarFromEveryTileIsNoMap) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  const Eigen::Isometry3d truth = test::pose(60.0, 25.0, 2.0, 0, 0, 0);
  Eigen::Isometry3d prior = truth;
  prior.translation().x() -= 360.0;  // 300 m beyond the map's west edge
  const auto result = relocalizer.relocalize(request(*river_, truth, prior, covariance(3.3, 10 * kDeg), 1));
  EXPECT_EQ(result.status, RelocalizationStatus::kNoMap);
  EXPECT_CONTAINS(result.reason, "no map tile");
  EXPECT_EQ(result.tiles, 0u);
}

// On the map's edge looking out: tiles exist but the scan hardly overlaps them.
TEST_F(relocalization_synthetic, AScanOfSomewhereElseIsNoMapOrRefused) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  const Eigen::Isometry3d truth = test::pose(60.0, 25.0, 2.0, 0, 0, 0);
  RelocalizationRequest r = request(*river_, truth, truth, covariance(3.3, 10 * kDeg), 2);
  for (auto& p : r.scan_sensor) p = Eigen::Vector3d(p.y() * 0.7 + 3.0, p.x() * 0.4 - 1.0, p.z());  // another geometry
  const auto result = relocalizer.relocalize(r);
  EXPECT_NE(result.status, RelocalizationStatus::kOk) << result.reason;
}

TEST_F(relocalization_synthetic, AnEmptyScanFailsWithAReason) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  RelocalizationRequest r;
  r.T_map_sensor_prior = test::pose(60.0, 25.0, 2.0, 0, 0, 0);
  r.prior_covariance = covariance(1.0, 5 * kDeg);
  const auto result = relocalizer.relocalize(r);
  EXPECT_EQ(result.status, RelocalizationStatus::kFailed);
  EXPECT_CONTAINS(result.reason, "empty scan: no valid point (0 points");
  EXPECT_EQ(result.T_map_sensor.matrix(), r.T_map_sensor_prior.matrix());  // the prior comes back unchanged
}

TEST_F(relocalization_synthetic, NanPointsAreCountedAndSkipped) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  const Eigen::Isometry3d truth = test::pose(95.0, 24.0, 2.0, 0, 0, 1.0 * kDeg);
  RelocalizationRequest r = request(*river_, truth, truth, covariance(0.6, 3 * kDeg), 3);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 150; ++i) r.scan_sensor.insert(r.scan_sensor.begin() + 37 * i, Eigen::Vector3d(i % 3 ? nan : inf, 1.0, 0.0));
  const auto result = relocalizer.relocalize(r);
  EXPECT_EQ(result.invalid_points, 150u);
  EXPECT_EQ(result.status, RelocalizationStatus::kOk) << result.reason;
  EXPECT_LT((result.T_map_sensor.translation() - truth.translation()).head<2>().norm(), 0.03);

  RelocalizationRequest all_nan;
  all_nan.scan_sensor.assign(40, Eigen::Vector3d(nan, nan, nan));
  all_nan.T_map_sensor_prior = truth;
  all_nan.prior_covariance = covariance(0.6, 3 * kDeg);
  const auto refused = relocalizer.relocalize(all_nan);
  EXPECT_EQ(refused.status, RelocalizationStatus::kFailed);
  EXPECT_EQ(refused.invalid_points, 40u);
  EXPECT_CONTAINS(refused.reason, "40 NaN/inf");
}

TEST_F(relocalization_synthetic, APriorWithoutUsableCovarianceOrHeightFails) {
  Relocalizer relocalizer(*tiles_, RelocalizerConfig{});
  const Eigen::Isometry3d truth = test::pose(60.0, 25.0, 2.0, 0, 0, 0);
  RelocalizationRequest r = request(*river_, truth, truth, covariance(1.0, 5 * kDeg), 4);
  r.prior_covariance(1, 1) = -1.0;
  EXPECT_CONTAINS(relocalizer.relocalize(r).reason, "invalid prior covariance");
  r.prior_covariance = covariance(1.0, 5 * kDeg);
  r.prior_covariance(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(relocalizer.relocalize(r).status, RelocalizationStatus::kFailed);
  r.prior_covariance = covariance(1.0, 5 * kDeg);
  r.T_map_sensor_prior.translation().z() += 5.0;  // the band is then nowhere near the scan's walls... in height
  const auto result = relocalizer.relocalize(r);
  EXPECT_EQ(result.status, RelocalizationStatus::kFailed);
  EXPECT_CONTAINS(result.reason, "height band");
}

}  // namespace
}  // namespace rivermap::relocalization
