#include "shared/sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rivermap::sim {

namespace {
constexpr std::array<std::string_view, 15> kSurfaceNames = {
    "wall", "stairs", "pier", "ladder", "pipe", "moored_boat", "building",
    "bridge_deck", "bridge_pier", "expressway_deck", "expressway_pillar",
    "foliage", "tree_trunk", "railing", "person"};
}

std::string_view toString(SurfaceClass surface) { return kSurfaceNames[static_cast<size_t>(surface)]; }

bool parseSurfaceClass(std::string_view text, SurfaceClass& out) {
  for (size_t i = 0; i < kSurfaceNames.size(); ++i)
    if (kSurfaceNames[i] == text) {
      out = static_cast<SurfaceClass>(i);
      return true;
    }
  return false;
}

double Reach::widthAt(double s_m) const {
  if (width_m.empty()) return 0.0;
  const double spacing = centerline.length_m() / static_cast<double>(std::max<size_t>(1, width_m.size() - 1));
  const double u = std::clamp(s_m / spacing, 0.0, static_cast<double>(width_m.size() - 1));
  const size_t i = std::min(static_cast<size_t>(u), width_m.size() - 2 + (width_m.size() == 1));
  if (i + 1 >= width_m.size()) return width_m.back();
  return width_m[i] + (u - static_cast<double>(i)) * (width_m[i + 1] - width_m[i]);
}

const Reach& World::reach(std::string_view name) const {
  for (const auto& r : reaches)
    if (r.name == name) return r;
  throw std::out_of_range("no reach named '" + std::string(name) + "'");
}

double World::signedDistanceToWater_m(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : reaches) {
    double d = 0.0;
    const double s = r.centerline.project(p, &d);
    best = std::min(best, d - 0.5 * r.widthAt(s));
  }
  return best;
}

double distanceToBoxSurface_m(const Box& box, const Eigen::Vector3d& p_map) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const Eigen::Vector3d d = p_map - box.center_m;
  const Eigen::Vector3d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  const Eigen::Vector3d q = local.cwiseAbs() - box.half_extents_m;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside > 0.0 ? outside : -inside;
}

}  // namespace rivermap::sim
