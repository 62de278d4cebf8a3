#include "shared/sim/water_surface.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::sim {

namespace {

struct WaveTrain {
  double length_m, direction_rad, phase_rad, share;  ///< share of the half height
};
// Two trains crossing at 90 deg: wind waves and a wake.
constexpr WaveTrain kTrains[] = {{4.1, 0.35, 0.0, 0.6}, {6.7, 1.92, 1.3, 0.4}};
constexpr double kGravity_mps2 = 9.81;

}  // namespace

double WaterSurface::heightAt(const Eigen::Vector2d& xy_m, double t_s) const {
  if (wave_height_m == 0.0) return level_m;
  double eta = 0.0;
  for (const WaveTrain& w : kTrains) {
    const double k = 2.0 * M_PI / w.length_m;
    const double period_s = 2.0 * M_PI / std::sqrt(kGravity_mps2 * k);  // deep water
    const double along = std::cos(w.direction_rad) * xy_m.x() + std::sin(w.direction_rad) * xy_m.y();
    // t is UTC seconds (1.7e9): the phase in whole periods is dropped before it loses its precision.
    const double cycles = std::fmod(t_s / period_s, 1.0);
    eta += w.share * std::sin(k * along - 2.0 * M_PI * cycles + w.phase_rad);
  }
  return level_m + 0.5 * wave_height_m * eta;
}

double WaterSurface::rangeTo(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double flat_range_m,
                             double t_s) const {
  if (wave_height_m == 0.0 || direction.z() >= 0.0) return flat_range_m;
  // The first crossing of the ray with the surface lies between the ranges to the crest and trough heights:
  // march from the crest in steps short against the waves, then bisect the step that crosses.
  const auto above = [&](double range) {
    const Eigen::Vector3d p = origin + range * direction;
    return p.z() - heightAt(p.head<2>(), t_s);
  };
  const double half = 0.5 * wave_height_m;
  const double near_m = std::max(0.0, (level_m + half - origin.z()) / direction.z());
  const double far_m = (level_m - half - origin.z()) / direction.z();
  const double step_m = 0.25;
  double a = near_m;
  for (double b = near_m + step_m;; b += step_m) {
    b = std::min(b, far_m);
    if (above(b) <= 0.0) {
      for (int i = 0; i < 30; ++i) {
        const double mid = 0.5 * (a + b);
        (above(mid) > 0.0 ? a : b) = mid;
      }
      return 0.5 * (a + b);
    }
    if (b >= far_m) return far_m;  // not reached for a surface within +-half
    a = b;
  }
}

}  // namespace rivermap::sim
