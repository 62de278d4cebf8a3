#pragma once
// A synthetic river for the relocalization tests, truth known by construction: two vertical revetments along
// map x (y = 15 and y = 35, x in [0, 150], three 50 m tiles), with buttresses standing proud of them at
// irregular spacing and a few round piers in the water; or the bare walls (a monotonous corridor). The map
// samples the surfaces on a 0.1 m grid within the height band 1.5..2.5 m; a scan samples them anew at
// random, with 2 cm noise, from a sensor at 2 m, within 60 m and a band of +-1 m around it.
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <vector>

#include "server/map_store/map_tile.hpp"

namespace rivermap::test {

struct Rectangle {  ///< origin + a u + b v, a, b in [0, 1]; vertical faces (u horizontal, v = (0, 0, height))
  Eigen::Vector3d origin, u, v;
};
struct Pier {  ///< vertical cylinder
  double x, y, radius;
};
struct River {
  std::vector<Rectangle> faces;
  std::vector<Pier> piers;
};

constexpr double kBandMin = 1.5, kBandMax = 2.5, kTileSize = 50.0;

inline map_store::MapTileGeometry riverGeometry() {
  map_store::MapTileGeometry g;
  g.tile_size_m = kTileSize;
  g.band_min_z_m = kBandMin;
  g.band_max_z_m = kBandMax;
  return g;
}

/// Walls 0..4 m high; with `features`, buttresses (0.9 m wide, 0.3 m deep) every 4-12 m on both banks and
/// three piers.
inline River makeRiver(bool features, std::uint32_t seed = 11) {
  River river;
  const Eigen::Vector3d up(0, 0, 4.0);
  for (const double y : {15.0, 35.0}) river.faces.push_back({{0, y, 0}, {150, 0, 0}, up});
  if (!features) return river;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> gap(4.0, 12.0);
  for (const double side : {+1.0, -1.0}) {
    const double wall = side > 0 ? 15.0 : 35.0, face = wall + side * 0.3;  // towards the water
    for (double x = gap(rng); x < 149.0; x += gap(rng)) {
      river.faces.push_back({{x, face, 0}, {0.9, 0, 0}, up});              // front
      river.faces.push_back({{x, wall, 0}, {0, face - wall, 0}, up});      // the two sides: along-bank normals
      river.faces.push_back({{x + 0.9, wall, 0}, {0, face - wall, 0}, up});
    }
  }
  river.piers = {{30.0, 25.0, 0.5}, {80.0, 22.0, 0.5}, {125.0, 28.0, 0.5}};
  return river;
}

/// Points on every surface: on a grid of `spacing_m` (map) or at random with `per_m2` density (scans),
/// z within [z_min, z_max], Gaussian noise `noise_m` per axis.
template <typename Emit>
inline void sampleRiver(const River& river, double z_min, double z_max, double spacing_m, double per_m2, double noise_m,
                        std::mt19937& rng, Emit&& emit) {
  std::normal_distribution<double> noise(0.0, noise_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto jitter = [&] { return noise_m > 0 ? Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) : Eigen::Vector3d::Zero(); };
  const auto onFace = [&](const Rectangle& f, double a, double b) {
    const Eigen::Vector3d p = f.origin + a * f.u + b * f.v;
    if (p.z() >= z_min && p.z() <= z_max) emit(Eigen::Vector3d(p + jitter()));
  };
  for (const auto& f : river.faces) {
    const double length = f.u.norm(), height = f.v.norm();
    if (spacing_m > 0) {
      for (double a = 0.5 * spacing_m; a < length; a += spacing_m)
        for (double b = 0.5 * spacing_m; b < height; b += spacing_m) onFace(f, a / length, b / height);
    } else {
      const int n = static_cast<int>(length * (z_max - z_min) * per_m2);
      for (int i = 0; i < n; ++i) onFace(f, unit(rng), (z_min + (z_max - z_min) * unit(rng)) / height);
    }
  }
  for (const auto& pier : river.piers) {
    const double circumference = 2 * M_PI * pier.radius;
    const int around = spacing_m > 0 ? static_cast<int>(circumference / spacing_m) : 0;
    const auto at = [&](double angle, double z) {
      if (z >= z_min && z <= z_max)
        emit(Eigen::Vector3d(Eigen::Vector3d(pier.x + pier.radius * std::cos(angle), pier.y + pier.radius * std::sin(angle), z) + jitter()));
    };
    if (spacing_m > 0) {
      for (int k = 0; k < around; ++k)
        for (double z = 0.5 * spacing_m; z < 4.0; z += spacing_m) at(2 * M_PI * k / around, z);
    } else {
      const int n = static_cast<int>(circumference * (z_max - z_min) * per_m2);
      for (int i = 0; i < n; ++i) at(2 * M_PI * unit(rng), z_min + (z_max - z_min) * unit(rng));
    }
  }
}

/// The map: band points on a 0.1 m grid, 5 mm noise.
inline std::vector<Eigen::Vector3f> riverMap(const River& river) {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3f> points;
  sampleRiver(river, kBandMin, kBandMax, 0.1, 0.0, 0.005, rng, [&](const Eigen::Vector3d& p) { points.push_back(p.cast<float>()); });
  return points;
}

/// A scan from T_map_sensor (sensor frame): 30 points per m^2 within 60 m, +-1 m of the sensor's height.
inline std::vector<Eigen::Vector3d> riverScan(const River& river, const Eigen::Isometry3d& T_map_sensor, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::Vector3d> points;
  const double z = T_map_sensor.translation().z();
  const Eigen::Isometry3d T_sensor_map = T_map_sensor.inverse();
  sampleRiver(river, z - 1.0, z + 1.0, 0.0, 30.0, 0.02, rng, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = T_sensor_map * p;
    if (q.norm() > 1.0 && q.norm() < 60.0) points.push_back(q);
  });
  return points;
}

}  // namespace rivermap::test
