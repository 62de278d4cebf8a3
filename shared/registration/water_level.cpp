#include "shared/registration/water_level.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::registration {
namespace {

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

double lidarHeightFromAntenna(double z_antenna_m, const Eigen::Vector3d& up_lidar, const Eigen::Vector3d& antenna_in_lidar_m) {
  return z_antenna_m - up_lidar.normalized().dot(antenna_in_lidar_m);
}

std::optional<WaterLevel> estimateWaterLevel(std::vector<WaterLevelSample> samples, const WaterLevelSettings& settings) {
  if (samples.size() < std::max<std::size_t>(settings.min_samples, 1)) return std::nullopt;
  std::vector<double> levels;
  levels.reserve(samples.size());
  for (const WaterLevelSample& s : samples) levels.push_back(s.level_m);
  const double mid = median(levels);
  for (double& l : levels) l = std::abs(l - mid);
  const double spread = 1.4826 * median(levels);
  const double cut = 3.0 * std::max(spread, settings.min_spread_m);
  samples.erase(std::remove_if(samples.begin(), samples.end(), [&](const WaterLevelSample& s) { return std::abs(s.level_m - mid) > cut; }),
                samples.end());
  WaterLevel w;
  w.samples = samples.size();
  w.level_m = mid;
  w.spread_m = spread;
  const auto [first, last] = std::minmax_element(samples.begin(), samples.end(),
                                                 [](const WaterLevelSample& a, const WaterLevelSample& b) { return a.stamp_s < b.stamp_s; });
  w.first_s = first->stamp_s;
  w.last_s = last->stamp_s;
  if (w.last_s - w.first_s >= 60.0) {
    double mean_t = 0.0, mean_z = 0.0;
    for (const WaterLevelSample& s : samples) mean_t += s.stamp_s, mean_z += s.level_m;
    mean_t /= static_cast<double>(samples.size());
    mean_z /= static_cast<double>(samples.size());
    double stt = 0.0, stz = 0.0;
    for (const WaterLevelSample& s : samples) {
      stt += (s.stamp_s - mean_t) * (s.stamp_s - mean_t);
      stz += (s.stamp_s - mean_t) * (s.level_m - mean_z);
    }
    w.change_m_per_h = stt > 0.0 ? 3600.0 * stz / stt : 0.0;
  }
  return w;
}

ChosenWaterLevel chooseWaterLevel(double gauge_m, const std::optional<WaterLevel>& measured, double agreement_m) {
  if (!measured || std::abs(measured->level_m - gauge_m) <= agreement_m) return {gauge_m, false};
  return {measured->level_m, true};
}

}  // namespace rivermap::registration
