// analyzeDegeneracy on point-to-plane normal equations built by hand from synthetic geometry: a straight
// corridor of two vertical walls (no floor: the water returns nothing), the same under a bridge deck, and a
// closed box room. Which axes a geometry constrains follows from J = [n^T, (p x n)^T]:
//  - walls with normals +-y constrain y, roll (through their height spread z) and yaw (length spread x);
//    x, z and pitch are free;
//  - a deck overhead (normal z) adds z, roll and pitch: only x stays free;
//  - a box constrains all six.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "shared/registration/degeneracy.hpp"
#include "tests/support/synthetic_scene.hpp"

namespace rivermap::registration {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
enum Axis { kX, kY, kZ, kRoll, kPitch, kYaw };

struct Equations {
  Matrix6d H = Matrix6d::Zero();
  std::size_t count = 0;
};

// Planes sampled by `count` points, their normals tilted by `tilt_rad` of noise (a real normal estimate).
void addPlane(Equations& eq, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v, int count,
              double tilt_rad, std::mt19937& rng) {
  test::Points points;
  test::addRectangle(points, origin, u, v, count, rng);
  std::normal_distribution<double> noise(0.0, tilt_rad);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  for (const auto& p : points) {
    const Eigen::Vector3d n = (normal + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).normalized();
    Eigen::Matrix<double, 1, 6> J;
    J << n.transpose(), p.cross(n).transpose();
    eq.H += J.transpose() * J;
    ++eq.count;
  }
}

Equations corridor(bool deck, double tilt_rad, std::mt19937& rng) {
  Equations eq;
  addPlane(eq, {-30, -6, -1.5}, {60, 0, 0}, {0, 0, 4}, 1000, tilt_rad, rng);
  addPlane(eq, {-30, 6, -1.5}, {0, 0, 4}, {60, 0, 0}, 1000, tilt_rad, rng);
  if (deck) addPlane(eq, {-5, -6, 4}, {10, 0, 0}, {0, 12, 0}, 300, tilt_rad, rng);
  return eq;
}

std::string flags(const DegeneracyReport& report) {
  std::string s;
  for (const bool d : report.axis_degenerate) s += d ? '1' : '0';
  std::ostringstream os;
  os << " directions " << report.degenerate_directions << " eigenvalues " << report.eigenvalues.transpose();
  return s + os.str();
}

TEST(registration_degeneracy, CorridorWithoutFloorFreesXZAndPitch) {
  std::mt19937 rng(11);
  for (const double tilt : {0.0, 1.0 * test::kDeg}) {
    const Equations eq = corridor(false, tilt, rng);
    const DegeneracyReport report = analyzeDegeneracy(eq.H, eq.count, DegeneracyConfig{});
    EXPECT_EQ(report.degenerate_directions, 3) << flags(report);
    EXPECT_TRUE(report.axis_degenerate[kX]) << "tilt " << tilt << ": " << flags(report);
    EXPECT_TRUE(report.axis_degenerate[kZ]) << "tilt " << tilt << ": " << flags(report);
    EXPECT_TRUE(report.axis_degenerate[kPitch]) << "tilt " << tilt << ": " << flags(report);
    EXPECT_FALSE(report.axis_degenerate[kY]) << flags(report);
    EXPECT_FALSE(report.axis_degenerate[kRoll]) << flags(report);
    EXPECT_FALSE(report.axis_degenerate[kYaw]) << flags(report);
    EXPECT_LT(report.axis_information[kX], 0.01);
    EXPECT_GT(report.axis_information[kY], 0.9);
  }
}

TEST(registration_degeneracy, CorridorUnderADeckFreesOnlyX) {
  std::mt19937 rng(12);
  for (const double tilt : {0.0, 1.0 * test::kDeg}) {
    const Equations eq = corridor(true, tilt, rng);
    const DegeneracyReport report = analyzeDegeneracy(eq.H, eq.count, DegeneracyConfig{});
    EXPECT_EQ(report.degenerate_directions, 1) << flags(report);
    EXPECT_TRUE(report.axis_degenerate[kX]) << flags(report);
    for (const Axis a : {kY, kZ, kRoll, kPitch, kYaw}) EXPECT_FALSE(report.axis_degenerate[a]) << "axis " << a << ": " << flags(report);
  }
}

TEST(registration_degeneracy, BoxRoomFlagsNothing) {
  std::mt19937 rng(13);
  Equations eq;
  const double tilt = 1.0 * test::kDeg;
  addPlane(eq, {-10, -8, -1.5}, {20, 0, 0}, {0, 0, 4.5}, 500, tilt, rng);  // walls y = -8, +8
  addPlane(eq, {-10, 8, -1.5}, {0, 0, 4.5}, {20, 0, 0}, 500, tilt, rng);
  addPlane(eq, {-10, -8, -1.5}, {0, 0, 4.5}, {0, 16, 0}, 400, tilt, rng);  // walls x = -10, +10
  addPlane(eq, {10, -8, -1.5}, {0, 16, 0}, {0, 0, 4.5}, 400, tilt, rng);
  addPlane(eq, {-10, -8, -1.5}, {0, 16, 0}, {20, 0, 0}, 500, tilt, rng);  // floor, ceiling
  addPlane(eq, {-10, -8, 3.0}, {20, 0, 0}, {0, 16, 0}, 500, tilt, rng);
  const DegeneracyReport report = analyzeDegeneracy(eq.H, eq.count, DegeneracyConfig{});
  EXPECT_FALSE(report.degenerate()) << flags(report);
  EXPECT_EQ(report.degenerate_directions, 0);
  for (const bool d : report.axis_degenerate) EXPECT_FALSE(d) << flags(report);
  EXPECT_TRUE(report.projection.isApprox(Matrix6d::Identity(), 1e-9));
}

TEST(registration_degeneracy, RemappingZeroesTheCorridorAxisAndKeepsTheOthers) {
  std::mt19937 rng(14);
  const Equations eq = corridor(true, 0.0, rng);
  const DegeneracyReport report = analyzeDegeneracy(eq.H, eq.count, DegeneracyConfig{});
  Vector6d update;
  update << 0.3, 0.2, 0.05, 0.01, -0.01, 0.02;  // m, m, m, rad, rad, rad
  const Vector6d projected = report.projection * update;
  EXPECT_NEAR(projected(kX), 0.0, 1e-9);
  for (const Axis a : {kY, kZ, kRoll, kPitch, kYaw}) EXPECT_NEAR(projected(a), update(a), 1e-9) << "axis " << a;
  // A projection: applying it twice changes nothing; an update along x alone vanishes.
  EXPECT_TRUE((report.projection * projected).isApprox(projected, 1e-12));
  EXPECT_NEAR((report.projection * Vector6d::Unit(kX)).norm(), 0.0, 1e-9);

  // With 1 deg noise on the normals the x direction mixes slightly with the others: still nearly removed.
  const Equations noisy = corridor(true, 1.0 * test::kDeg, rng);
  const Vector6d p2 = analyzeDegeneracy(noisy.H, noisy.count, DegeneracyConfig{}).projection * update;
  EXPECT_NEAR(p2(kX), 0.0, 0.01);
  EXPECT_NEAR(p2(kY), 0.2, 0.005);
}

TEST(registration_degeneracy, NoCorrespondencesMeansEverythingIsDegenerate) {
  const DegeneracyReport report = analyzeDegeneracy(Matrix6d::Zero(), 0, DegeneracyConfig{});
  EXPECT_EQ(report.degenerate_directions, 6);
  for (const bool d : report.axis_degenerate) EXPECT_TRUE(d);
  EXPECT_TRUE(report.projection.isZero());
}

}  // namespace
}  // namespace rivermap::registration
