// rivermap-relocalize: relocalizes one PCD scan against a map folder from a given prior and prints the result
// (status, pose, covariance diagonal, fitness, inlier ratio, degeneracy, timings). Exit 0 for ok, 3 for
// degenerate, 4 for no_map, 2 for failed, 1 for bad input.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d poseFrom(const std::vector<double>& v) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(v[5] * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3] * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

Eigen::Vector3d rpyDeg(const Eigen::Matrix3d& R) {  // z-y-x angles
  return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(-std::clamp(R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0))) / kDeg;
}

int exitCode(rivermap::relocalization::RelocalizationStatus status) {
  using S = rivermap::relocalization::RelocalizationStatus;
  switch (status) {
    case S::kOk: return 0;
    case S::kDegenerate: return 3;
    case S::kNoMap: return 4;
    case S::kFailed: return 2;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // tiles and scans stay in the heap
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "rivermap-relocalize: relocalize a LiDAR scan (PCD, sensor frame) against a rivermap map folder from a prior\n"
      "pose and its uncertainty. A prior poorer than the fine stage's capture range (--sigma times 3 beyond\n"
      "0.3 m or 1.5 deg) runs the coarse branch-and-bound search over x, y and yaw on the map's height band first;\n"
      "LMedS point-to-plane ICP over the tiles follows. Prints status (ok, degenerate, no_map, failed) and its\n"
      "reason, T_map_sensor, the covariance diagonal, fitness, inlier ratio, degenerate axes and timings.\n"
      "Exit 0 ok, 3 degenerate, 4 no_map, 2 failed, 1 bad input. See docs/relocalization.md."};
  std::string map_folder, scan_path;
  std::vector<double> prior{0, 0, 0, 0, 0, 0}, sigma{1.0, 1.0, 0.05, 1.0, 1.0, 5.0};
  double stamp_s = 0.0;
  app.add_option("map", map_folder, "map folder (map.json, tiles/)")->required();
  app.add_option("scan", scan_path, "scan PCD in the sensor frame (a sweep or a downsampled one)")->required();
  app.add_option("--prior", prior, "prior T_map_sensor: x y z [m] roll pitch yaw [deg]")->expected(6)->required();
  app.add_option("--sigma", sigma, "prior 1-sigma: x y z [m] roll pitch yaw [deg] (map axes)")->expected(6)->capture_default_str();
  app.add_option("--stamp", stamp_s, "scan time [UTC s], echoed")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    for (double s : sigma)
      if (!(s > 0.0) || !std::isfinite(s)) throw rivermap::InputError("--sigma: every value must be positive and finite");
    rivermap::io::LidarCloud cloud;
    rivermap::io::readLidarPcd(scan_path, cloud);
    rivermap::relocalization::RelocalizationRequest request;
    request.stamp_s = stamp_s;
    request.T_map_sensor_prior = poseFrom(prior);
    request.prior_covariance.setZero();
    for (int a = 0; a < 6; ++a) {
      const double s = sigma[static_cast<std::size_t>(a)] * (a >= 3 ? kDeg : 1.0);
      request.prior_covariance(a, a) = s * s;
    }
    request.scan_sensor.reserve(cloud.size());
    for (const auto& p : cloud) request.scan_sensor.emplace_back(p.x, p.y, p.z);

    const rivermap::relocalization::RelocalizerConfig config;
    const Eigen::Vector2d reach = Eigen::Vector2d(3.0 * sigma[0], 3.0 * sigma[1]) + Eigen::Vector2d::Constant(config.scan.max_range_m + 1.0);
    const Eigen::Vector2d center(prior[0], prior[1]);
    rivermap::relocalization::TileLoadStats load;
    const auto load_start = std::chrono::steady_clock::now();
    auto tiles = rivermap::relocalization::InMemoryTiles::fromMapFolder(map_folder, rivermap::map_store::MapTileConfig{}, &load,
                                                                        center - reach, center + reach);
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    rivermap::relocalization::Relocalizer relocalizer(tiles, config);
    const auto r = relocalizer.relocalize(request);

    std::printf("map %s: %zu tiles near the prior loaded in %.2f s (read %.2f s, built %.2f s, %.1f MiB)\n", map_folder.c_str(),
                load.tiles, load_s, load.read_s, load.build_s, static_cast<double>(load.memory_bytes) / (1024.0 * 1024.0));
    std::printf("scan %s: %zu points, %zu invalid (NaN/inf), %zu in the height band\n", scan_path.c_str(), r.input_points,
                r.invalid_points, r.band_points);
    std::printf("status %s: %s\n", toString(r.status), r.reason.c_str());
    const Eigen::Vector3d t = r.T_map_sensor.translation(), rpy = rpyDeg(r.T_map_sensor.linear());
    std::printf("T_map_sensor xyz_m %.4f %.4f %.4f  rpy_deg %.4f %.4f %.4f\n", t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z());
    std::printf("sigma (covariance diagonal) xyz_m %.4f %.4f %.4f  rpy_deg %.4f %.4f %.4f\n", std::sqrt(r.covariance(0, 0)),
                std::sqrt(r.covariance(1, 1)), std::sqrt(r.covariance(2, 2)), std::sqrt(r.covariance(3, 3)) / kDeg,
                std::sqrt(r.covariance(4, 4)) / kDeg, std::sqrt(r.covariance(5, 5)) / kDeg);
    std::printf("fitness_m %.4f  inlier_ratio %.3f  inliers %zu of %zu  coarse %s (score %.3f, second peak %.3f, %zu points)  "
                "icp iterations %d  tiles %zu\n",
                r.fitness_m, r.inlier_ratio, r.inliers, r.fine_points, r.coarse_used ? "yes" : "no", r.coarse_score,
                r.second_peak_ratio, r.coarse_points, r.icp_iterations, r.tiles);
    const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    std::printf("degenerate:");
    bool any = false;
    for (int a = 0; a < 6; ++a)
      if (r.degenerate[static_cast<std::size_t>(a)]) std::printf(" %s", axes[a]), any = true;
    std::printf(any ? "\n" : " none\n");
    std::printf("timings_ms coarse %.2f fine %.2f total %.2f\n", r.timings.coarse_ms, r.timings.fine_ms, r.timings.total_ms);
    return exitCode(r.status);
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-relocalize: %s\n", error.what());
    return 1;
  }
}
