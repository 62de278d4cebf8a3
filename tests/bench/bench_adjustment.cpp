// The offline adjustments' cost: the paper's trajectory (interpolation and traverses, the baseline) against the
// least squares over the whole pass (with its second round after a slip, and with the matches' covariance), on
// the same odometry and GNSS, in one process. Prints a table of seconds and ratios to the baseline.
// Input: a pass and its odom-frame odometry (rivermap-odometry --odom, with the run's --log for the matches'
// sigmas), or by default a synthetic 700 s pass at 2.5 m/s (FIX every 0.2 s but for a 60 s cover) whose
// odometry slips 12 deg once. Allocator: glibc defaults (the adjustment allocates once per call).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "client/pipeline/frame_log.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "client/positioning/least_squares_adjustment.hpp"
#include "client/positioning/match_edge_covariance.hpp"
#include "client/positioning/offline_trajectory.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "shared/io/tum_trajectory.hpp"

namespace {

using namespace rivermap;
using Clock = std::chrono::steady_clock;

struct Inputs {
  positioning::OdometryTrajectory odometry;
  std::vector<positioning::GnssObservation> gnss;
  positioning::Extrinsics extrinsics;
  std::vector<positioning::SweepMatchSigmas> sigmas;  ///< empty: none
};

Inputs synthetic() {
  Inputs in;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02), step(0.0, 0.002);
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();
  double yaw = 0.0, odom_yaw = 0.0;
  for (int i = 0; i < 7000; ++i) {
    const double t = 0.1 * i;
    const double turn = 0.1 * 0.004 * std::sin(t / 60.0);
    yaw += turn;
    odom_yaw += turn + (i == 2000 ? 12.0 * M_PI / 180.0 : 0.0);  // one slipped match
    p += 0.25 * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
    q += 0.25 * Eigen::Vector3d(std::cos(odom_yaw), std::sin(odom_yaw), 0.0) + Eigen::Vector3d(step(rng), step(rng), 0.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = positioning::rotZ(odom_yaw);
    T.translation() = q;
    in.odometry.push_back({t, T});
    if (i % 2 == 0 && !(t > 300.0 && t < 360.0))
      in.gnss.push_back({t, p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)), 0.02, 0.05,
                         nmea::SolutionKind::kRtkFixed, 2.5});
    in.sigmas.push_back({true, {0.002, 0.001, 0.001, 1e-4, 1e-4, 4e-5}});
  }
  return in;
}

Inputs fromRun(const std::string& pass_dir, const std::string& odom, const std::string& log, const std::string& lidar) {
  Inputs in;
  pipeline::PassOdometryResult gnss;
  const std::filesystem::path folder(pass_dir);
  pipeline::loadPassGnss(dataset::readManifest(folder / "manifest.json"), folder, lidar, gnss);
  in.gnss = gnss.gnss;
  in.extrinsics = gnss.extrinsics;
  in.odometry = pipeline::asOdometry(io::readTum(odom));
  if (!log.empty()) in.sigmas = pipeline::readMatchSigmas(log, in.odometry);
  return in;
}

template <typename F>
double bestOf(int runs, F&& f) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_adjustment: the least squares over a pass against the paper's offline trajectory (baseline),\n"
               "same odometry and GNSS, one process; prints seconds (best of --runs) and the ratio to the baseline"};
  std::string pass_dir, odom, log, lidar = "vlp32c";
  int runs = 3;
  app.add_option("--pass", pass_dir, "a pass folder (its manifest and GNSS log); default: the synthetic pass");
  app.add_option("--odometry", odom, "with --pass: its odom-frame odometry (rivermap-odometry --odom)");
  app.add_option("--log", log, "with --pass: the run's per-frame log, for the matches' sigmas");
  app.add_option("--lidar", lidar, "the pass's LiDAR the odometry ran on")->capture_default_str();
  app.add_option("--runs", runs, "runs per row; the best is printed")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!pass_dir.empty() && odom.empty()) throw InputError("--pass needs --odometry (rivermap-odometry --odom)");
    const Inputs in = pass_dir.empty() ? synthetic() : fromRun(pass_dir, odom, log, lidar);
    std::printf("bench_adjustment  %s: %zu frames, %zu GNSS epochs; allocator: glibc defaults; one thread\n",
                pass_dir.empty() ? "synthetic pass (one 12 deg slip)" : pass_dir.c_str(), in.odometry.size(), in.gnss.size());
    positioning::LeastSquaresResult last;
    const double paper_s = bestOf(runs, [&] { positioning::paperOfflineTrajectory(in.odometry, in.gnss, in.extrinsics); });
    const double lsq_s = bestOf(runs, [&] { last = positioning::adjustLeastSquares(in.odometry, in.gnss, in.extrinsics); });
    const positioning::LeastSquaresResult hand = last;
    double matched_s = 0.0;
    if (!in.sigmas.empty()) {
      positioning::LeastSquaresSettings with_matches;
      with_matches.edge_covariance = positioning::matchEdgeCovariance(in.sigmas);
      matched_s = bestOf(runs, [&] { last = positioning::adjustLeastSquares(in.odometry, in.gnss, in.extrinsics, with_matches); });
    }
    std::printf("%-44s %10s %8s %12s %8s\n", "method", "seconds", "ratio", "iterations", "slips");  // iterations: of the last round
    std::printf("%-44s %10.3f %8.2f %12s %8s\n", "paper's offline trajectory (baseline)", paper_s, 1.0, "-", "-");
    std::printf("%-44s %10.3f %8.2f %12d %8zu\n", "least squares, hand-set sigmas", lsq_s, lsq_s / paper_s, hand.iterations,
                hand.slips_s.size());
    if (!in.sigmas.empty())
      std::printf("%-44s %10.3f %8.2f %12d %8zu\n", "least squares, with the matches' covariance", matched_s,
                  matched_s / paper_s, last.iterations, last.slips_s.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_adjustment: %s\n", e.what());
    return 1;
  }
}
