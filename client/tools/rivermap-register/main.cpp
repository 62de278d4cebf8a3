// rivermap-register: registers two PCD clouds with the odometry's LMedS ICP and prints T_target_source, the
// fitness and the inlier ratio (for checking calibrations and scan pairs).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "shared/registration/lmeds_icp.hpp"
#include "shared/registration/local_map.hpp"
#include "client/odometry/scan_preprocessor.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/lidar_pcd.hpp"

namespace {

Eigen::Isometry3d guessFrom(const std::vector<double>& v) {
  constexpr double kDeg = M_PI / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(v[5] * kDeg, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3] * kDeg, Eigen::Vector3d::UnitX())).toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rivermap-register: align SOURCE.pcd to TARGET.pcd with least-median-of-squares ICP (the odometry's\n"
               "matcher) and print T_target_source (4x4 and x y z [m], roll pitch yaw [deg]), the fitness (inlier\n"
               "residual RMS), the inlier ratio and the per-axis degeneracy. Exit 2 when the match fails."};
  std::string source_path, target_path, metric = "point-to-plane";
  std::vector<double> guess{0, 0, 0, 0, 0, 0};
  int iterations = 30;
  app.add_option("source", source_path, "cloud to move (PCD)")->required();
  app.add_option("target", target_path, "reference cloud (PCD)")->required();
  app.add_option("--guess", guess, "initial T_target_source: x y z [m] roll pitch yaw [deg]")->expected(6);
  app.add_option("--metric", metric, "point-to-plane or point-to-point")->capture_default_str()
      ->check(CLI::IsMember({"point-to-point", "point-to-plane"}));
  app.add_option("--iterations", iterations, "maximum ICP iterations")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const rivermap::io::LidarCloud source = rivermap::io::readLidarPcd(source_path);
    const rivermap::io::LidarCloud target = rivermap::io::readLidarPcd(target_path);
    rivermap::odometry::PreprocessConfig preprocess;
    preprocess.deskew = false;
    preprocess.min_range_m = 0.0;
    preprocess.max_range_m = 1e6;
    rivermap::odometry::ScanPreprocessor preprocessor(preprocess);
    std::vector<Eigen::Vector3d> all, sampled;
    preprocessor.process(target, Eigen::Isometry3d::Identity(), 0.0, all, sampled);
    rivermap::registration::LocalMapConfig map_config;
    map_config.max_distance_m = 1e6;
    rivermap::registration::LocalMap map(map_config);
    map.insert(preprocessor.mapPoints());
    preprocessor.process(source, Eigen::Isometry3d::Identity(), 0.0, all, sampled);
    if (sampled.empty() || map.empty()) throw rivermap::InputError("no valid points in " + (sampled.empty() ? source_path : target_path));
    rivermap::registration::IcpConfig icp_config;
    icp_config.metric = metric == "point-to-point" ? rivermap::registration::IcpMetric::kPointToPoint
                                                   : rivermap::registration::IcpMetric::kPointToPlane;
    icp_config.max_iterations = iterations;
    icp_config.prior_information.fill(0.0);  // no motion model here: the data alone decide
    icp_config.remap_degenerate = false;     // report degeneracy, do not hold axes at the guess
    rivermap::registration::LmedsIcp icp(icp_config);
    const auto result = icp.align(sampled, map, guessFrom(guess));
    const Eigen::Matrix4d T = result.T_map_sensor.matrix();
    const Eigen::Matrix3d R = result.T_map_sensor.rotation();  // z-y-x angles, each near 0 for small turns
    const Eigen::Vector3d rpy = Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(-std::clamp(R(2, 0), -1.0, 1.0)),
                                                std::atan2(R(1, 0), R(0, 0))) * 180.0 / M_PI;
    std::printf("T_target_source =\n");
    for (int r = 0; r < 4; ++r) std::printf("  %12.6f %12.6f %12.6f %12.6f\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
    const Eigen::Vector3d t = result.T_map_sensor.translation();
    std::printf("xyz_m %.4f %.4f %.4f  rpy_deg %.4f %.4f %.4f\n", t.x(), t.y(), t.z(), rpy.x(), rpy.y(), rpy.z());
    std::printf("fitness_rmse_m %.4f  inlier_ratio %.4f  inliers %zu of %zu sampled  iterations %d  converged %s\n",
                result.rmse_m, result.inlier_ratio, result.inliers, sampled.size(), result.iterations,
                result.converged ? "yes" : "no");
    const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
    std::printf("degenerate:");
    for (int a = 0; a < 6; ++a)
      if (result.degeneracy.axis_degenerate[static_cast<size_t>(a)]) std::printf(" %s", axes[a]);
    std::printf(result.degeneracy.degenerate() ? "\n" : " none\n");
    return result.inliers >= 6 ? 0 : 2;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-register: %s\n", error.what());
    return 1;
  }
}
