// rivermap-sim: generates the passes of a simulated urban river into dataset folders and prints a summary.
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "shared/core/input_error.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/scenario.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"
#include "shared/sim/world_summary.hpp"

namespace {

void printPassSummary(const rivermap::sim::PassSummary& s) {
  std::printf("\npass %-12s %s\n", s.pass.c_str(), s.folder.string().c_str());
  std::printf("  duration %.1f s, distance %.1f m\n", s.duration_s, s.distance_m);
  for (const auto& [name, lidar] : s.lidars)
    std::printf("  lidar %-8s %6zu frames, %7.0f points/frame, %.1f ms/frame ray casting (%.2f Mrays/s)\n", name.c_str(),
                lidar.frames, lidar.mean_points, lidar.frames ? 1e3 * lidar.render_seconds / static_cast<double>(lidar.frames) : 0.0,
                lidar.render_seconds > 0 ? 1e-6 * static_cast<double>(lidar.rays) / lidar.render_seconds : 0.0);
  std::size_t epochs = 0;
  for (const auto& [kind, count] : s.gnss_epochs) epochs += count;
  std::printf("  gnss %zu epochs:", epochs);
  for (const auto& [kind, count] : s.gnss_epochs)
    std::printf(" %s %.1f%%", kind.c_str(), 100.0 * static_cast<double>(count) / static_cast<double>(std::max<std::size_t>(1, epochs)));
  std::printf(" (wrong fix %zu epochs)\n", s.wrong_fix_epochs);
  std::printf("  sections:");
  for (const char* kind : {"open_sky", "short_cover", "long_cover", "monotonous_wall"})
    std::printf(" %s %.0f m", kind, s.section_length_m.at(kind));
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Sweeps are large and rendered by the thousand: keep freed blocks in the heap instead of unmapping them.
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);

  CLI::App app{
      "rivermap-sim: simulate an urban river (revetments, bridges, an expressway, buildings, water, tide) with a\n"
      "boat carrying a horizontal VLP-32C, a diagonal VLP-16 and an RTK GNSS receiver, and write each pass as a\n"
      "dataset folder (docs/dataset-format.md): PCD sweeps, an NMEA log, TUM ground truth, section labels.\n"
      "Runs are reproducible: the same scenario and seed give the same files."};
  std::string scenario_name = "demo", out_dir, only_pass;
  int threads = 2;
  double duration_s = 0.0;
  bool no_lidar = false, describe = false;
  long long seed = -1, world_seed = -1;
  app.add_option("-s,--scenario", scenario_name, "named scenario (tiny, demo, starts, canal, fast) or a scenario JSON file")->capture_default_str();
  app.add_option("-o,--out", out_dir, "output folder (default: out/<scenario>); passes become sub-folders");
  app.add_option("-p,--pass", only_pass, "generate only this pass (default: all passes of the scenario)");
  app.add_option("-j,--threads", threads, "threads rendering LiDAR sweeps")->capture_default_str()->check(CLI::Range(1, 64));
  app.add_option("--duration", duration_s, "cut every pass after this many seconds (0: whole pass)")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "override the scenario's sampling seed (motion, GNSS and LiDAR noise)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--world-seed", world_seed,
                 "override the scenario's world seed (the layout of buildings, moored boats and bank features;\n"
                 "default: the scenario's world_seed, else its seed)")
      ->check(CLI::Range(0LL, 0xffffffffLL));
  std::string profile;
  app.add_option("--profile", profile,
                 "model defaults the scenario starts from, replacing its own 'profile': easy (receiver noise only,\n"
                 "as the project was first measured) or river (multipath, a wandering FLOAT bias, wrong re-fixes,\n"
                 "an optimistic or pessimistic GST, a clock offset; docs/scenario-format.md)")
      ->check(CLI::IsMember({"easy", "river"}));
  app.add_flag("--no-lidar", no_lidar, "skip the LiDAR sweeps (GNSS, ground truth and labels only)");
  std::string lidar_format = "pcd";
  app.add_option("--lidar-format", lidar_format,
                 "pcd: one PCD file per sweep; capture: each LiDAR's packets as its pcap capture (what the sensor sends,\n"
                 "with position packets and PPS; about a fifth of the disk), decoded by every tool that reads the pass")
      ->capture_default_str()->check(CLI::IsMember({"pcd", "capture"}));
  app.add_flag("--describe", describe, "print the world (reaches, bridges, expressway, monotonous banks) and exit");
  CLI11_PARSE(app, argc, argv);

  try {
    rivermap::sim::ScenarioConfig scenario = rivermap::sim::loadScenario(scenario_name, profile);
    if (seed >= 0) scenario.seed = static_cast<unsigned>(seed);
    if (world_seed >= 0) scenario.world_seed = world_seed;
    const rivermap::sim::World world = rivermap::sim::buildWorld(scenario);
    std::printf("%s", rivermap::sim::describeWorld(scenario, world).c_str());
    if (describe) return 0;
    const std::filesystem::path folder = out_dir.empty() ? std::filesystem::path("out") / scenario.name : std::filesystem::path(out_dir);
    std::filesystem::create_directories(folder);
    std::vector<std::string> pass_names;
    for (const auto& pass : scenario.passes) pass_names.push_back(pass.name);
    rivermap::sim::writeWorldJson(folder / "world.json", world, pass_names);

    rivermap::sim::GenerateOptions options;
    options.threads = threads;
    options.write_lidar = !no_lidar;
    options.lidar_format = lidar_format == "capture" ? rivermap::sim::LidarFormat::kCapture : rivermap::sim::LidarFormat::kPcd;
    options.max_duration_s = duration_s;
    // On a terminal the progress line is redrawn in place; in a log, one line per 10 % and per stage.
    const bool terminal = ::isatty(STDERR_FILENO) != 0;
    options.progress = [terminal, last_stage = std::string(), last_decile = -1](const std::string& stage,
                                                                              double fraction) mutable {
      const int decile = static_cast<int>(fraction * 10.0);
      if (terminal) {
        std::fprintf(stderr, "\r  %-16s %5.1f%%%s", stage.c_str(), 100.0 * fraction, fraction >= 1.0 ? "\n" : "");
      } else if (stage != last_stage || decile != last_decile) {
        std::fprintf(stderr, "  %-16s %3d%%\n", stage.c_str(), 10 * decile);
      }
      last_stage = stage;
      last_decile = decile;
    };
    bool found = only_pass.empty();
    for (std::size_t i = 0; i < scenario.passes.size(); ++i) {
      if (!only_pass.empty() && scenario.passes[i].name != only_pass) continue;
      found = true;
      std::fprintf(stderr, "generating pass '%s'\n", scenario.passes[i].name.c_str());
      printPassSummary(rivermap::sim::generatePass(scenario, world, i, folder, options));
    }
    if (!found) throw rivermap::InputError("--pass: scenario '" + scenario.name + "' has no pass '" + only_pass + "'");
    return 0;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-sim: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-sim: failed: %s\n", error.what());
    return 1;
  }
}
