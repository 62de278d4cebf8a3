#include "client/pipeline/pass_water_level.hpp"

#include <algorithm>
#include <cmath>

#include "client/pipeline/pass_odometry.hpp"

namespace rivermap::pipeline {

std::optional<double> fixAntennaHeightAt(const std::vector<positioning::GnssObservation>& gnss, double stamp_s,
                                         double tolerance_s) {
  const auto after = std::lower_bound(gnss.begin(), gnss.end(), stamp_s,
                                      [](const positioning::GnssObservation& o, double t) { return o.stamp_s < t; });
  std::optional<double> best;
  double best_dt = tolerance_s;
  for (auto it : {after, after == gnss.begin() ? gnss.end() : std::prev(after)}) {
    if (it == gnss.end() || !it->isFix()) continue;
    const double dt = std::abs(it->stamp_s - stamp_s);
    if (dt <= best_dt) best_dt = dt, best = it->p_map_antenna.z();
  }
  return best;
}

std::vector<registration::WaterLevelSample> startWaterLevelSamples(const dataset::PassDataset& pass, const std::string& lidar,
                                                                  std::size_t first,
                                                                  const std::vector<positioning::GnssObservation>& gnss,
                                                                  const positioning::Extrinsics& extrinsics,
                                                                  const registration::WaterPlaneConfig& water,
                                                                  std::size_t wanted, std::size_t max_sweeps) {
  const auto& entry = pass.manifest().lidar(lidar);
  const auto& frames = pass.frames(lidar);
  const double half_sweep_s = 0.5 / entry.rate_hz;
  // The mounting's up axis and height: a floating boat stays within centimetres and a few degrees of them.
  const Eigen::Vector3d up_guess = entry.T_body_sensor.linear().transpose() * Eigen::Vector3d::UnitZ();
  const double height_guess_m = entry.T_body_sensor.translation().z();
  const Eigen::Vector3d lever_m = extrinsics.antennaInLidar_m();
  registration::WaterPlaneFinder finder(water);
  io::LidarCloud cloud;
  std::vector<Eigen::Vector3d> points;
  std::vector<registration::WaterLevelSample> samples;
  for (std::size_t i = first; i < frames.size() && i < first + max_sweeps && samples.size() < wanted; ++i) {
    const std::optional<double> z_antenna = fixAntennaHeightAt(gnss, frames[i].stamp_s, half_sweep_s);
    if (!z_antenna) continue;
    pass.loadFrame(lidar, i, cloud);
    points.clear();
    for (const io::LidarPoint& p : cloud)
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) points.emplace_back(p.x, p.y, p.z);
    if (const auto plane = finder.find(points, up_guess, height_guess_m))
      samples.push_back({frames[i].stamp_s, registration::lidarHeightFromAntenna(*z_antenna, plane->up_sensor, lever_m) - plane->height_m});
  }
  return samples;
}

std::vector<registration::WaterLevelSample> runWaterLevelSamples(const PassOdometryResult& result, double sweep_period_s) {
  const Eigen::Vector3d lever_m = result.extrinsics.antennaInLidar_m();
  std::vector<registration::WaterLevelSample> samples;
  for (const FrameLog& f : result.frames) {
    if (!f.seeded_by_gnss || !f.estimate.water) continue;
    const std::optional<double> z_antenna = fixAntennaHeightAt(result.gnss, f.stamp_s, 0.5 * sweep_period_s);
    if (z_antenna)
      samples.push_back({f.stamp_s, registration::lidarHeightFromAntenna(*z_antenna, f.estimate.water->up_sensor, lever_m) -
                                        f.estimate.water->height_m});
  }
  return samples;
}

}  // namespace rivermap::pipeline
