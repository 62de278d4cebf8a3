#include "shared/sim/mounting_error.hpp"

#include "shared/sim/seeds.hpp"

#include <cmath>
#include <random>

namespace rivermap::sim {

namespace {

Eigen::Vector3d randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d v;
  do
    for (int a = 0; a < 3; ++a) v[a] = normal(rng);  // one draw per statement: argument order is the compiler's
  while (v.norm() < 1e-6);
  return v.normalized();
}

}  // namespace

Eigen::Isometry3d trueMounting(const LidarConfig& lidar, unsigned scenario_seed) {
  const Eigen::Isometry3d configured = lidar.T_body_sensor.transform();
  if (lidar.mounting_error_deg == 0.0 && lidar.mounting_error_m == 0.0) return configured;
  std::mt19937_64 rng(mixSeed(mixSeed(scenario_seed, 0x6d6f756e74ull), stableHash(lidar.name)));
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  error.linear() = Eigen::AngleAxisd(lidar.mounting_error_deg * M_PI / 180.0, randomUnit(rng)).toRotationMatrix();
  error.translation() = lidar.mounting_error_m * randomUnit(rng);
  return configured * error;
}

}  // namespace rivermap::sim
