// Simulator throughput: rays/s and VLP-32C / VLP-16 frames/s on one core, in the demo world, against a
// brute-force caster (every box per ray) on the same rays as the baseline. Prints a table.
// Allocator: glibc malloc with M_MMAP_THRESHOLD 256 MiB and M_TRIM_THRESHOLD 512 MiB (as rivermap-sim).
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <random>
#include <sys/resource.h>

#include "shared/sim/boat_motion.hpp"
#include "shared/sim/lidar_model.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/ray_caster.hpp"
#include "shared/sim/world_builder.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_sim: simulator ray casting throughput on one core (demo world, survey pass)"};
  std::string scenario_name = "demo";
  int frames = 200, baseline_rays = 20000;
  app.add_option("--scenario", scenario_name, "scenario")->capture_default_str();
  app.add_option("--frames", frames, "sweeps per sensor")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--baseline-rays", baseline_rays, "rays for the brute-force baseline")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  using namespace rivermap::sim;
  const ScenarioConfig scenario = loadScenario(scenario_name);
  auto start = Clock::now();
  const World world = buildWorld(scenario);
  const double world_s = secondsSince(start);
  start = Clock::now();
  const RayCaster caster(world.boxes, 0);
  const double bvh_s = secondsSince(start);
  const PassConfig& pass = scenario.passes.front();
  const Route route = buildRoute(world, pass);
  const BoatTrajectory boat = BoatTrajectory::generate(route, pass, parseUtc(pass.start_utc, "start"), scenario.seed);

  std::printf("bench_sim  scenario %s: %zu boxes, %zu BVH nodes; world %.1f ms, BVH %.1f ms\n", scenario.name.c_str(),
              world.boxes.size(), caster.nodeCount(), 1e3 * world_s, 1e3 * bvh_s);
  std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB; one thread\n\n");
  std::printf("%-22s %10s %12s %12s %12s\n", "case", "frames", "ms/frame", "frames/s", "Mrays/s");

  // Sweeps spread over the whole pass, so bridges, the expressway and open stretches all count.
  const double span_s = boat.endStamp() - boat.startStamp() - 1.0;
  rivermap::io::LidarCloud cloud;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> sample_rays;
  for (const auto& lidar : scenario.lidars) {
    const LidarModel model(lidar, caster, pass.water_level_m);
    cloud.reserve(model.raysPerSweep());
    std::size_t points = 0;
    start = Clock::now();
    for (int i = 0; i < frames; ++i) {
      model.scan(boat, boat.startStamp() + span_s * i / frames, static_cast<std::uint64_t>(i), cloud);
      points += cloud.size();
    }
    const double s = secondsSince(start);
    std::printf("%-22s %10d %12.2f %12.1f %12.2f   (%.0f points/frame)\n", (lidar.model + " sweep").c_str(), frames,
                1e3 * s / frames, frames / s, 1e-6 * static_cast<double>(model.raysPerSweep()) * frames / s,
                static_cast<double>(points) / frames);
  }

  // Same rays through the BVH and through every box: the acceleration structure's speed-up.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < baseline_rays; ++i) {
    const Eigen::Isometry3d T = boat.T_map_body(boat.startStamp() + span_s * unit(rng));
    const double azimuth = 2.0 * M_PI * unit(rng), elevation = (-25.0 + 40.0 * unit(rng)) * M_PI / 180.0;
    sample_rays.emplace_back(T * Eigen::Vector3d(0, 0, 1.8),
                             T.linear() * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation)));
  }
  RayHit hit;
  std::size_t hits_bvh = 0, hits_brute = 0;
  start = Clock::now();
  for (const auto& [o, d] : sample_rays) hits_bvh += caster.cast(o, d, 200.0, hit) ? 1 : 0;
  const double bvh_rays_s = secondsSince(start);
  start = Clock::now();
  for (const auto& [o, d] : sample_rays) hits_brute += caster.castBruteForce(o, d, 200.0, hit) ? 1 : 0;
  const double brute_rays_s = secondsSince(start);
  const double n = static_cast<double>(sample_rays.size());
  std::printf("\n%-22s %12s %12s\n", "ray caster", "Mrays/s", "hits");
  std::printf("%-22s %12.2f %12zu\n", "BVH", 1e-6 * n / bvh_rays_s, hits_bvh);
  std::printf("%-22s %12.3f %12zu\n", "brute force (baseline)", 1e-6 * n / brute_rays_s, hits_brute);
  std::printf("%-22s %12.1fx\n", "speed-up", brute_rays_s / bvh_rays_s);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("\npeak resident memory %.1f MiB\n", static_cast<double>(usage.ru_maxrss) / 1024.0);
  return hits_bvh == hits_brute ? 0 : 1;
}
