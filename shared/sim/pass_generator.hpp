#pragma once
// Generates one pass of a scenario into a dataset folder (docs/dataset-format.md): LiDAR sweeps as PCD,
// the NMEA log, ground truth (TUM), section labels, the manifest. The folder is written under a temporary
// name and renamed when complete, so an interrupted run never leaves a half-written pass.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "shared/sim/scenario.hpp"
#include "shared/sim/world.hpp"

namespace rivermap::sim {

enum class LidarFormat {
  kPcd,      ///< one PCD per sweep (points in the sensor frame, per-point time and ring)
  kCapture,  ///< the sensor's packets in a pcap capture, as a real Velodyne sends them (about a fifth the size)
};

struct GenerateOptions {
  int threads = 2;               ///< sweeps are independent: each thread renders its own frames
  bool write_lidar = true;       ///< false: GNSS, ground truth and labels only (fast)
  LidarFormat lidar_format = LidarFormat::kPcd;
  double max_duration_s = 0.0;   ///< > 0: stop the pass after this long
  std::function<void(const std::string& stage, double fraction)> progress;  ///< may be empty
};

struct LidarSummary {
  std::size_t frames = 0;
  double mean_points = 0.0;
  double render_seconds = 0.0;  ///< CPU time spent ray casting, summed over threads
  std::size_t rays = 0;
};

struct PassSummary {
  std::string pass;
  std::filesystem::path folder;
  double duration_s = 0.0, distance_m = 0.0;
  std::map<std::string, LidarSummary> lidars;
  std::map<std::string, std::size_t> gnss_epochs;     ///< by solution kind name
  std::map<std::string, double> section_length_m;     ///< open_sky, short_cover, long_cover, monotonous_wall
  std::size_t wrong_fix_epochs = 0;
};

/// Seconds since the Unix epoch of "YYYY-MM-DDThh:mm:ss[.sss]Z"; throws InputError naming `where`.
double parseUtc(const std::string& iso, const std::string& where);

PassSummary generatePass(const ScenarioConfig& scenario, const World& world, std::size_t pass_index,
                         const std::filesystem::path& scenario_folder, const GenerateOptions& options);

}  // namespace rivermap::sim
