#pragma once
// Synthetic geometry for the odometry tests: points sampled on planes and cylinders, so that every point's
// true surface is known; a structured scene (revetments, an end wall, pillars, a bridge deck) and a corridor.
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "shared/io/lidar_pcd.hpp"

namespace rivermap::test {

constexpr double kDeg = M_PI / 180.0;
using Points = std::vector<Eigen::Vector3d>;

/// `count` points uniformly on the rectangle origin + a u + b v, a in [0, 1], b in [0, 1].
inline void addRectangle(Points& out, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                         int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < count; ++i) out.push_back(origin + unit(rng) * u + unit(rng) * v);
}

/// `count` points on a vertical cylinder of `radius` around (x, y), z in [z0, z1].
inline void addPillar(Points& out, double x, double y, double radius, double z0, double z1, int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * M_PI * unit(rng);
    out.emplace_back(x + radius * std::cos(a), y + radius * std::sin(a), z0 + (z1 - z0) * unit(rng));
  }
}

/// A structured scene around the origin (map frame, z up, sensor height 0): revetments at y = -8 and y = +9,
/// an end wall at x = 22, three pillars and a bridge deck 4 m up. `density` points per square metre.
inline Points structuredScene(double density, std::mt19937& rng) {
  Points p;
  const auto n = [&](double area) { return static_cast<int>(area * density); };
  addRectangle(p, {-25, -8, -1.5}, {47, 0, 0}, {0, 0, 4.5}, n(47 * 4.5), rng);   // right revetment
  addRectangle(p, {-25, 9, -1.5}, {47, 0, 0}, {0, 0, 4.5}, n(47 * 4.5), rng);    // left revetment
  addRectangle(p, {22, -8, -1.5}, {0, 17, 0}, {0, 0, 4.5}, n(17 * 4.5), rng);    // end wall
  addRectangle(p, {-4, -8, 4.0}, {7, 0, 0}, {0, 17, 0}, n(7 * 17), rng);         // deck underside
  const double pillar_area = 2 * M_PI * 0.4 * 5.5;
  addPillar(p, 6, 3, 0.4, -1.5, 4.0, n(pillar_area), rng);
  addPillar(p, -7, -4, 0.4, -1.5, 4.0, n(pillar_area), rng);
  addPillar(p, 13, -2.5, 0.4, -1.5, 4.0, n(pillar_area), rng);
  return p;
}

/// A straight corridor along x: vertical walls at y = -6 and y = +6, z in [-1.5, 2.5], no floor (water).
inline Points corridor(double density, std::mt19937& rng) {
  Points p;
  const int n = static_cast<int>(60 * 4 * density);
  addRectangle(p, {-30, -6, -1.5}, {60, 0, 0}, {0, 0, 4}, n, rng);
  addRectangle(p, {-30, 6, -1.5}, {60, 0, 0}, {0, 0, 4}, n, rng);
  return p;
}

/// Points as a LiDAR cloud with every point at time 0 (no motion during the sweep).
inline io::LidarCloud toCloud(const Points& points) {
  io::LidarCloud cloud;
  cloud.reserve(points.size());
  for (const auto& p : points) {
    io::LidarPoint q;
    q.x = static_cast<float>(p.x());
    q.y = static_cast<float>(p.y());
    q.z = static_cast<float>(p.z());
    cloud.push_back(q);
  }
  return cloud;
}

inline Eigen::Isometry3d pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// Rotation angle of T [rad].
inline double angleOf(const Eigen::Isometry3d& T) { return Eigen::AngleAxisd(T.rotation()).angle(); }

}  // namespace rivermap::test
