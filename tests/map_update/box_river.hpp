#pragma once
// A small river of boxes for the map-update tests: two quay walls 20 m apart, a boat moored at the north wall,
// a pontoon built later at the south wall, and a 360 x 30 deg scanner (1 x 2 deg) cast against them.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

namespace rivermap::map_update::test {

struct Box {
  Eigen::Vector3d min_m, max_m;
};

inline const Box kNorthWall{{-60, 10, -1}, {60, 11, 4}};
inline const Box kSouthWall{{-60, -11, -1}, {60, -10, 4}};
inline const Box kMooredBoat{{5, 7.4, 0}, {15, 10, 1.5}};
inline const Box kPontoon{{-20, -10, 0}, {-12, -7.5, 0.7}};
inline const Box kWallBehindTheBoat{{5, 10, -1}, {15, 10, 1.5}};  // its face, hidden in the map by the moored boat

/// Distance along the unit ray to the box, or infinity (slab method).
inline double hitDistance(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const Box& box) {
  double t_near = 0.0, t_far = INFINITY;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(dir[axis]) < 1e-12) {
      if (origin[axis] < box.min_m[axis] || origin[axis] > box.max_m[axis]) return INFINITY;
      continue;
    }
    double t0 = (box.min_m[axis] - origin[axis]) / dir[axis], t1 = (box.max_m[axis] - origin[axis]) / dir[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far ? t_near : INFINITY;
}

/// A 360 x 30 deg scan at 1 x 2 deg, sensor frame = map axes at `position` (rotation applied by the caller).
inline std::vector<Eigen::Vector3f> scanOf(const std::vector<Box>& river, const Eigen::Isometry3d& T_map_sensor) {
  std::vector<Eigen::Vector3f> points;
  for (int elevation = -15; elevation <= 15; elevation += 2)
    for (int azimuth = 0; azimuth < 360; ++azimuth) {
      const double el = elevation * M_PI / 180.0, az = azimuth * M_PI / 180.0;
      const Eigen::Vector3d dir_sensor(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const Eigen::Vector3d dir = T_map_sensor.linear() * dir_sensor;
      double nearest = INFINITY;
      for (const Box& box : river) nearest = std::min(nearest, hitDistance(T_map_sensor.translation(), dir, box));
      if (nearest < 80.0) points.push_back((dir_sensor * nearest).cast<float>());
    }
  return points;
}

inline Eigen::Isometry3d poseAt(double x_m, double yaw_rad = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, 0.0, 2.0);
  return T;
}

}  // namespace rivermap::map_update::test
