#pragma once
// Helpers shared by the simulator tests: hand-built worlds and straight routes, CSV splitting, and an error
// catcher. Everything here is independent of the code under test (no ray casting, no world building).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "shared/core/input_error.hpp"
#include "shared/sim/boat_motion.hpp"
#include "shared/sim/world.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::sim::test {

using rivermap::test::errorOf;

constexpr double kDeg = M_PI / 180.0;
constexpr double kKnot_mps = 1852.0 / 3600.0;



/// A long straight river (1.2 km, 30-36 m wide) with one survey pass along it and no LiDAR: for receiver tests.
/// `building_height_m` ("[6, 9]": open sky almost throughout) and extra fields of the gnss block (each followed
/// by a comma) make the variants.
inline std::string straightRiverScenario(const std::string& building_height_m, const std::string& gnss_fields = "") {
  return R"({
  "name": "straight_river", "seed": 5,
  "projection": {"kind": "local_enu", "origin": {"latitude_deg": 35.684, "longitude_deg": 139.774,
                 "height_ellipsoidal_m": 38.0}, "geoid_separation_m": 36.7},
  "world": {"reaches": [{"name": "main", "control_points_m": [[0, 0], [600, 0], [1200, 0]], "width_m": [30, 36]}],
            "building_height_m": )" + building_height_m + R"(},
  "passes": [{"name": "survey", "start_utc": "2023-05-12T03:00:00Z",
              "route": [{"reach": "main", "from_s_m": 5, "to_s_m": 1195}]}],
  "lidars": [],
  "gnss": {)" + gnss_fields + R"("T_body_antenna": {"translation_m": [-0.8, 0.3, 2.4]}}
})";
}

inline Box makeBox(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw_rad = 0.0,
                   SurfaceClass surface = SurfaceClass::kWall, PassMask passes = kAllPasses) {
  Box b;
  b.center_m = center;
  b.half_extents_m = half;
  b.yaw_rad = yaw_rad;
  b.surface = surface;
  b.passes = passes;
  return b;
}

/// A straight route from `from` to `to` (map xy) with a constant width.
inline Route straightRoute(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double width_m) {
  Route route;
  route.path = Polyline::smoothThrough({from, to}, 1.0);
  route.width_m.assign(route.path.points().size(), width_m);
  return route;
}

inline PassConfig simplePass(double water_level_m = 0.0) {
  PassConfig pass;
  pass.name = "test";
  pass.water_level_m = water_level_m;
  return pass;
}

inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(field);
  return out;
}

/// Lines of a text file (without the header when `skip_header`).
inline std::vector<std::string> readLines(const std::string& path, bool skip_header) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && skip_header) {
      first = false;
      continue;
    }
    first = false;
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

/// Roll and pitch of a z-y-x (yaw, pitch, roll) rotation, computed from the matrix.
inline double rollOf(const Eigen::Matrix3d& R) { return std::atan2(R(2, 1), R(2, 2)); }
inline double pitchOf(const Eigen::Matrix3d& R) { return -std::asin(std::clamp(R(2, 0), -1.0, 1.0)); }
inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Whether map xy lies inside the footprint of a yawed box, by `margin_m` (negative: allow outside).
inline bool insideFootprint(const Box& b, const Eigen::Vector2d& xy, double margin_m) {
  const Eigen::Vector2d d = xy - b.center_m.head<2>();
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
  return std::abs(lx) <= b.half_extents_m.x() - margin_m && std::abs(ly) <= b.half_extents_m.y() - margin_m;
}

}  // namespace rivermap::sim::test
