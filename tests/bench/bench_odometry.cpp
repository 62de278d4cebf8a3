// Odometry throughput and accuracy on one core: rivermap's LidarOdometry (preprocessing + LMedS ICP against
// the local voxel map + map update) against PCL's IterativeClosestPoint<PointXYZ, PointXYZ> in the same
// process, on the same frames preloaded into memory (disk is not measured). Prints a table.
//
// Fairness, stated: both get the same initial guess rule, the ground truth's relative motion applied to the
// method's own previous estimate, and the same source points (our ScanPreprocessor's sampled points, with
// the same configuration, deskewed with the method's own constant-velocity estimate). PCL's target is the
// previous sweep's map points (our 0.25 m voxel representatives, deskewed, in that sweep's sensor frame):
// scan-to-scan, since a PCL kd-tree over a changing local map would be rebuilt every sweep anyway; its
// per-sweep kd-tree build is counted. PCL: at most --pcl-iterations iterations, correspondences up to
// --pcl-distance, transformation epsilon 1e-6 (1 mm of translation, as our convergence_m). A third row runs
// ours with its own motion model as the guess (how the odometry runs in the field).
// Allocator: glibc malloc with M_MMAP_THRESHOLD 256 MiB and M_TRIM_THRESHOLD 512 MiB (as rivermap-odometry).
#include <malloc.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "client/odometry/lidar_odometry.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using rivermap::Trajectory;
double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

Eigen::Isometry3d scaled(const Eigen::Isometry3d& T, double fraction) {
  const Eigen::AngleAxisd r(T.rotation());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(r.angle() * fraction, r.axis()).toRotationMatrix();
  out.translation() = T.translation() * fraction;
  return out;
}

struct Accuracy {
  double horizontal_rmse_m = 0.0, rmse_3d_m = 0.0, final_horizontal_m = 0.0;
};

Accuracy accuracyOf(const Trajectory& estimate, const Trajectory& truth) {
  Accuracy a;
  double h2 = 0.0, d2 = 0.0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const Eigen::Vector3d e = estimate[i].T_map_frame.translation() - truth[i].T_map_frame.translation();
    h2 += e.head<2>().squaredNorm();
    d2 += e.squaredNorm();
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, estimate.size()));
  a.horizontal_rmse_m = std::sqrt(h2 / n);
  a.rmse_3d_m = std::sqrt(d2 / n);
  if (!estimate.empty())
    a.final_horizontal_m = (estimate.back().T_map_frame.translation() - truth[estimate.size() - 1].T_map_frame.translation()).head<2>().norm();
  return a;
}

struct RunResult {
  Trajectory trajectory;
  double seconds = 0.0;
  double peak_mib = 0.0;
  std::string note;
};

// Ours: LidarOdometry::process per sweep; the guess is `prior_from_truth` ? previous * truth step : motion model.
RunResult runOurs(const std::vector<rivermap::io::LidarCloud>& clouds, const Trajectory& truth,
                  const rivermap::odometry::OdometryConfig& config, bool prior_from_truth) {
  rivermap::odometry::LidarOdometry odometry(config);
  // The true motion, known as well as a running odometry knows its own.
  odometry.reset(truth[0].T_map_frame, truth[0].T_map_frame.inverse() * truth[1].T_map_frame, config.motion.nominal);
  RunResult run;
  run.trajectory.reserve(clouds.size());
  std::size_t matched = 0;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    std::optional<Eigen::Isometry3d> prior;
    if (prior_from_truth && i > 0)
      prior = run.trajectory.back().T_map_frame * (truth[i - 1].T_map_frame.inverse() * truth[i].T_map_frame);
    const auto estimate = odometry.process(clouds[i], truth[i].stamp_s, prior);
    matched += estimate.matched ? 1 : 0;
    run.trajectory.push_back({truth[i].stamp_s, estimate.T_map_lidar});
  }
  run.seconds = secondsSince(start);
  run.peak_mib = peakMiB();
  run.note = std::to_string(matched) + " matched";
  return run;
}

struct PclTimes {
  double target_s = 0.0, align_s = 0.0;
  double mean_iterations_fitness = 0.0;
  std::size_t converged = 0;
};

RunResult runPcl(const std::vector<rivermap::io::LidarCloud>& clouds, const Trajectory& truth,
                 const rivermap::odometry::OdometryConfig& config, int iterations, double distance_m, PclTimes& times) {
  rivermap::odometry::ScanPreprocessor preprocessor(config.preprocess);
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setMaximumIterations(iterations);
  icp.setMaxCorrespondenceDistance(distance_m);
  icp.setTransformationEpsilon(1e-6);
  icp.setEuclideanFitnessEpsilon(1e-8);
  pcl::PointCloud<pcl::PointXYZ>::Ptr source(new pcl::PointCloud<pcl::PointXYZ>), target(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  std::vector<Eigen::Vector3d> deskewed, sampled;
  const auto toPcl = [](const std::vector<Eigen::Vector3d>& points, pcl::PointCloud<pcl::PointXYZ>& out) {
    out.clear();
    out.reserve(points.size());
    for (const auto& p : points) out.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  };
  RunResult run;
  run.trajectory.reserve(clouds.size());
  const Eigen::Isometry3d first_motion = truth[0].T_map_frame.inverse() * truth[1].T_map_frame;
  const auto start = Clock::now();
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    // Deskew with our own constant-velocity estimate, as LidarOdometry does.
    Eigen::Isometry3d motion = first_motion;
    if (i >= 2) {
      const auto& a = run.trajectory[i - 2];
      const auto& b = run.trajectory[i - 1];
      motion = scaled(a.T_map_frame.inverse() * b.T_map_frame, config.sweep_duration_s / (b.stamp_s - a.stamp_s));
    }
    preprocessor.process(clouds[i], motion, config.sweep_duration_s, deskewed, sampled);
    Eigen::Isometry3d estimate = truth[0].T_map_frame;
    if (i > 0) {
      const Eigen::Isometry3d guess = truth[i - 1].T_map_frame.inverse() * truth[i].T_map_frame;  // T_previous_current
      auto t0 = Clock::now();
      toPcl(sampled, *source);
      icp.setInputSource(source);
      icp.setInputTarget(target);  // the kd-tree is built inside align()
      times.target_s += secondsSince(t0);
      t0 = Clock::now();
      if (!source->empty() && !target->empty()) {
        icp.align(aligned, guess.matrix().cast<float>());
        times.align_s += secondsSince(t0);
        times.converged += icp.hasConverged() ? 1 : 0;
        Eigen::Isometry3d step(icp.getFinalTransformation().cast<double>());
        estimate = run.trajectory.back().T_map_frame * step;
      } else {
        estimate = run.trajectory.back().T_map_frame * guess;
      }
    }
    run.trajectory.push_back({truth[i].stamp_s, estimate});
    // This sweep's map points, in its own sensor frame, are the next sweep's target.
    target.reset(new pcl::PointCloud<pcl::PointXYZ>);
    toPcl(preprocessor.mapPoints(), *target);
  }
  run.seconds = secondsSince(start);
  run.peak_mib = peakMiB();
  run.note = std::to_string(times.converged) + " converged";
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_odometry: LiDAR odometry frames/s and ATE on one core, rivermap against PCL's ICP, on preloaded frames"};
  std::string pass_dir = "out/demo/survey", lidar = "vlp32c";
  std::size_t frames = 600, first = 0;
  int pcl_iterations = 30;
  double pcl_distance = 1.0;
  bool skip_pcl = false;
  app.add_option("--pass", pass_dir, "dataset pass folder (build/bin/rivermap-sim --scenario demo --pass survey -o out/demo)")->capture_default_str();
  app.add_option("--lidar", lidar, "which LiDAR of the pass")->capture_default_str();
  app.add_option("--frames", frames, "sweeps to run (fewer if the pass is shorter)")->capture_default_str()->check(CLI::Range(2, 1000000));
  app.add_option("--first", first, "first sweep")->capture_default_str();
  app.add_option("--pcl-iterations", pcl_iterations, "PCL ICP: maximum iterations")->capture_default_str();
  app.add_option("--pcl-distance", pcl_distance, "PCL ICP: maximum correspondence distance [m]")->capture_default_str();
  app.add_flag("--no-pcl", skip_pcl, "skip the PCL baseline");
  std::string metric = "point-to-point";
  app.add_option("--metric", metric, "our ICP metric: point-to-point (the library's default, the figures before 2026-12-17) "
                                     "or point-to-plane (the CLIs' and the product's, on planes only)")
      ->capture_default_str()
      ->check(CLI::IsMember({"point-to-point", "point-to-plane"}));
  CLI11_PARSE(app, argc, argv);
  if (!std::filesystem::is_directory(pass_dir)) {
    std::fprintf(stderr,
                 "bench_odometry: pass folder '%s' not found. Generate it first, e.g.\n"
                 "  build/bin/rivermap-sim --scenario demo --pass survey -o out/demo   (~80 s, 7 GB)\n"
                 "  build/bin/rivermap-sim --scenario tiny --pass survey -o out/tiny\n",
                 pass_dir.c_str());
    return 2;
  }
  try {
    const auto pass = rivermap::dataset::PassDataset::open(pass_dir);
    const auto& index = pass.frames(lidar);
    const Trajectory all_truth = pass.lidarGroundTruth(lidar);
    if (all_truth.size() != index.size()) throw rivermap::InputError(pass_dir + ": ground truth and frame index differ in length");
    if (first + 2 > index.size()) throw rivermap::InputError(pass_dir + ": fewer than 2 sweeps from --first");
    const std::size_t n = std::min(frames, index.size() - first);
    Trajectory truth(all_truth.begin() + static_cast<std::ptrdiff_t>(first), all_truth.begin() + static_cast<std::ptrdiff_t>(first + n));
    auto start = Clock::now();
    std::vector<rivermap::io::LidarCloud> clouds(n);
    std::size_t points = 0;
    for (std::size_t i = 0; i < n; ++i) {
      pass.loadFrame(lidar, first + i, clouds[i]);
      points += clouds[i].size();
    }
    const double load_s = secondsSince(start);
    const double loaded_mib = static_cast<double>(points * sizeof(rivermap::io::LidarPoint)) / (1024.0 * 1024.0);
    double distance_m = 0.0;
    for (std::size_t i = 1; i < n; ++i) distance_m += (truth[i].T_map_frame.translation() - truth[i - 1].T_map_frame.translation()).norm();

    // The library's defaults (point-to-point, remapping) plus the water-level prior as runPassOdometry sets it
    // (a floating boat's height and tilt; PCL has no such prior, which is part of what is compared).
    rivermap::odometry::OdometryConfig config;
    config.sweep_duration_s = 1.0 / pass.manifest().lidar(lidar).rate_hz;
    config.icp.level_prior = true;
    rivermap::odometry::levelOnWater(config, pass.manifest().water_level_m, pass.manifest().lidar(lidar).T_body_sensor.translation().z());
    if (metric == "point-to-plane") config.icp.metric = rivermap::registration::IcpMetric::kPointToPlane;

    std::printf("bench_odometry  %s %s: %zu sweeps from %zu (%.0f points/sweep, %.1f m travelled), loaded in %.1f s "
                "(%.0f MiB in memory, peak %.0f MiB)\n",
                pass_dir.c_str(), lidar.c_str(), n, first, static_cast<double>(points) / static_cast<double>(n), distance_m,
                load_s, loaded_mib, peakMiB());
    std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB; one thread\n");
    std::printf("ours: LMedS ICP %s, %d iterations max, %d sampled points, local map %.1f m voxels, level prior; "
                "PCL: IterativeClosestPoint<PointXYZ,PointXYZ>, %d iterations max, correspondences <= %.2f m, "
                "transformation epsilon 1e-6, target = previous sweep's map points\n",
                metric == "point-to-plane" ? "point-to-plane on planes only" : "point-to-point", config.icp.max_iterations,
                config.preprocess.max_sampled_points, config.map.voxel_size_m, pcl_iterations, pcl_distance);
    std::printf("guess: truth's relative motion applied to the method's own previous estimate (row 3: our motion model)\n\n");
    std::printf("%-34s %9s %10s %10s %12s %12s %12s %10s  %s\n", "method", "frames", "ms/frame", "frames/s", "ATE h RMSE m",
                "ATE 3D RMSE m", "final h err m", "peak MiB", "note");

    const auto row = [&](const char* name, const RunResult& r) {
      const Accuracy a = accuracyOf(r.trajectory, truth);
      std::printf("%-34s %9zu %10.2f %10.1f %12.3f %12.3f %12.3f %10.0f  %s\n", name, n, 1e3 * r.seconds / static_cast<double>(n),
                  static_cast<double>(n) / r.seconds, a.horizontal_rmse_m, a.rmse_3d_m, a.final_horizontal_m, r.peak_mib, r.note.c_str());
      return a;
    };
    const RunResult ours = runOurs(clouds, truth, config, true);
    const Accuracy ours_accuracy = row("rivermap LidarOdometry", ours);
    RunResult pcl_run;
    PclTimes pcl_times;
    if (!skip_pcl) {
      pcl_run = runPcl(clouds, truth, config, pcl_iterations, pcl_distance, pcl_times);
      row("PCL IterativeClosestPoint", pcl_run);
    }
    const RunResult own = runOurs(clouds, truth, config, false);
    row("rivermap, motion-model guess", own);
    if (!skip_pcl) {
      std::printf("\nratio ours / PCL: %.1fx the frames/s (PCL per frame: %.2f ms source+target set-up, %.2f ms align "
                  "incl. kd-tree; the rest is the shared preprocessing)\n",
                  pcl_run.seconds / ours.seconds, 1e3 * pcl_times.target_s / static_cast<double>(n - 1),
                  1e3 * pcl_times.align_s / static_cast<double>(n - 1));
    }
    std::printf("peak resident memory %.1f MiB (of which the preloaded sweeps %.0f MiB)\n", peakMiB(), loaded_mib);
    return std::isfinite(ours_accuracy.horizontal_rmse_m) ? 0 : 1;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "bench_odometry: %s\n", error.what());
    return 1;
  }
}
