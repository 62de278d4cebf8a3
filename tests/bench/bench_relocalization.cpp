// Relocalization against the survey map, on navigation-pass scans (the other day: water 0.3 m higher, moored
// boats moved): rivermap's relocalizer (coarse branch and bound + LMedS point-to-plane ICP, with refusal)
// against PCL's NormalDistributionsTransform and IterativeClosestPoint in the same process, on the same
// scans, map and priors. Prints a table. One thread.
//
// Priors (seeded RNG, the same for every method): the true T_map_sensor moved horizontally by a random
// direction and a distance uniform in [0, max], turned in yaw uniformly within +-max, and moved by up to
// +-5 cm in z and +-0.5 deg in roll and pitch (a floating boat's height and tilt are known to that from the
// water level and gravity). Class A: 2 m / 10 deg; class B: 10 m / 30 deg. The declared covariance puts 3
// sigma at the maximum of each axis. Success: status ok with horizontal error <= 5 cm and yaw error <= 0.2 deg
// (the "strict" column also asks 3D error <= 5 cm and the whole rotation <= 0.2 deg). Wrong-ok: status ok
// outside that tolerance (gross: beyond 0.3 m or 1 deg). PCL has no status: "converged" is its ok.
// Two more sets must never come back ok: priors 300 m from every tile (must be no_map) and "kidnapped"
// priors, on the map but at another scan's true pose at least 150 m away (class B window).
//
// Fairness, stated: PCL gets the same source points (our scan selection: the band points at the prior, one
// per 0.3 m voxel, at most 2000), the prior as its initial guess (it has no global search) and the whole
// map as its target, built once (its build time is printed apart and not in the per-scan times). Settings:
// the best of the few tried on demo (NDT at Autoware's 2 m voxels, step 0.1 stops near the prior; ICP at 1 m
// correspondences does worse than at 2 m): NDT resolution 3 m, step 0.3, epsilon 0.01, 60 iterations; ICP
// correspondences up to 2 m, 50 iterations, epsilon 1e-6. All are options.
// Allocator: glibc malloc with M_MMAP_THRESHOLD 256 MiB and M_TRIM_THRESHOLD 512 MiB (as the programs).
#include <malloc.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>
#include <random>

#include "server/relocalization/in_memory_tiles.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/map/map_folder.hpp"
#include "tests/support/relocalization_data.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using rivermap::relocalization::RelocalizationStatus;
constexpr double kDeg = M_PI / 180.0;
double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

double peakMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct PriorClass {
  const char* name;
  double max_xy_m, max_yaw_rad;
};
constexpr double kMaxZ_m = 0.05, kMaxTilt_rad = 0.5 * kDeg;

struct Case {
  std::size_t scan = 0;
  Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
  rivermap::relocalization::Matrix6d covariance = rivermap::relocalization::Matrix6d::Identity();
};

rivermap::relocalization::Matrix6d covarianceOf(double max_xy_m, double max_yaw_rad) {
  rivermap::relocalization::Matrix6d P = rivermap::relocalization::Matrix6d::Zero();
  const double sigmas[6] = {max_xy_m / 3, max_xy_m / 3, kMaxZ_m / 3, kMaxTilt_rad / 3, kMaxTilt_rad / 3, max_yaw_rad / 3};
  for (int a = 0; a < 6; ++a) P(a, a) = sigmas[a] * sigmas[a];
  return P;
}

Eigen::Isometry3d perturbed(const Eigen::Isometry3d& truth, const PriorClass& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  const double direction = 2.0 * M_PI * unit(rng), distance = c.max_xy_m * unit(rng);
  const double yaw = c.max_yaw_rad * sym(rng), z = kMaxZ_m * sym(rng), roll = kMaxTilt_rad * sym(rng), pitch = kMaxTilt_rad * sym(rng);
  Eigen::Isometry3d prior = truth;
  prior.translation() += Eigen::Vector3d(distance * std::cos(direction), distance * std::sin(direction), z);
  prior.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix() *
                   truth.linear();
  return prior;
}

struct Errors {
  double horizontal_m, yaw_rad, translation_m, rotation_rad;
};
Errors errorsOf(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  const Eigen::Isometry3d d = truth.inverse() * estimate;
  const Eigen::Matrix3d R = estimate.linear() * truth.linear().transpose();
  return {(estimate.translation() - truth.translation()).head<2>().norm(), std::abs(std::atan2(R(1, 0), R(0, 0))),
          (estimate.translation() - truth.translation()).norm(), Eigen::AngleAxisd(d.rotation()).angle()};
}
bool withinTolerance(const Errors& e) { return e.horizontal_m <= 0.05 && e.yaw_rad <= 0.2 * kDeg; }
bool withinStrict(const Errors& e) { return e.translation_m <= 0.05 && e.rotation_rad <= 0.2 * kDeg; }
bool gross(const Errors& e) { return e.horizontal_m > 0.3 || e.yaw_rad > 1.0 * kDeg; }

double pct(std::size_t part, std::size_t whole) {
  return 100.0 * static_cast<double>(part) / static_cast<double>(std::max<std::size_t>(1, whole));
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size() - 1) + 0.5))];
}

// Tallies of one method on one class.
struct Tally {
  std::size_t cases = 0, ok = 0, success = 0, strict = 0, wrong_ok = 0, gross_ok = 0;
  std::map<std::string, std::size_t> statuses;
  std::vector<double> ms, ok_horizontal_m, ok_yaw_deg;
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_section;  ///< section -> (success, cases)
  void add(bool is_ok, const std::string& status, const Errors& e, double ms_taken, const std::string& section) {
    ++cases;
    ++statuses[status];
    ms.push_back(ms_taken);
    const bool good = is_ok && withinTolerance(e);
    auto& s = by_section[section];
    s.first += good ? 1 : 0;
    ++s.second;
    if (!is_ok) return;
    ++ok;
    ok_horizontal_m.push_back(e.horizontal_m);
    ok_yaw_deg.push_back(e.yaw_rad / kDeg);
    if (good) ++success;
    if (withinStrict(e)) ++strict;
    if (!good) ++wrong_ok;
    if (gross(e)) ++gross_ok;
  }
};

void printRow(const char* method, const char* cls, const Tally& t) {
  std::string statuses;
  for (const auto& [name, count] : t.statuses) statuses += name + " " + std::to_string(count) + "  ";
  std::printf("%-22s %-6s %6zu %8.2f %8.2f %8.3f %6zu %9.4f %9.3f %8.2f %8.2f  %s\n", method, cls, t.cases, pct(t.success, t.cases),
              pct(t.strict, t.cases), pct(t.wrong_ok, t.cases), t.gross_ok, percentile(t.ok_horizontal_m, 0.5),
              percentile(t.ok_yaw_deg, 0.5), percentile(t.ms, 0.5), percentile(t.ms, 0.99), statuses.c_str());
}

std::string sectionOf(const std::vector<rivermap::SectionLabel>& labels, double stamp_s) {
  if (labels.empty()) return "all";
  const auto& label = rivermap::io::labelAt(labels, stamp_s);
  if (label.monotonous_wall) return "monotonous";
  return std::string(rivermap::toString(label.cover));
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const std::vector<Eigen::Vector3d>& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  return cloud;
}

}  // namespace

double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (const double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

bool tileKnob(const std::string& key) {
  for (const char* name : {"point_spacing_m", "normal_radius_m", "max_thickness_m", "voxel_size_m", "grid_resolution_m", "grid_sigma_m"})
    if (key == name) return true;
  return false;
}

// Applies `--set KEY=VALUE` settings; `tile_config` null: relocalizer settings only (a baseline shares the tiles).
void applySettings(const std::vector<std::string>& settings, rivermap::relocalization::RelocalizerConfig& config,
                   rivermap::map_store::MapTileConfig* tile_config) {
  rivermap::map_store::MapTileConfig unused;
  rivermap::map_store::MapTileConfig& tiles = tile_config ? *tile_config : unused;
  std::map<std::string, double*> knobs{
      {"wide_iterations_d", nullptr}, {"wide_min_scale_m", &config.wide_min_scale_m}, {"hold_sigma_m", &config.hold_sigma_m},
      {"min_evidence", &config.min_evidence}, {"evidence_offset_m", &config.valley.evidence_offset_m},
      {"valley_step_m", &config.valley.step_m}, {"valley_tau_m", &config.valley.tau_m}, {"distinct_m", &config.valley.distinct_m},
      {"ambiguity_ratio", &config.ambiguity_ratio}, {"ambiguity_margin", &config.ambiguity_margin},
      {"min_overlap", &config.min_overlap}, {"min_inlier_ratio", &config.min_inlier_ratio}, {"max_fitness_m", &config.max_fitness_m},
      {"inlier_distance_m", &config.inlier_distance_m},
      {"yaw_step_cells", &config.coarse.yaw_step_cells}, {"coarse_max_range_m", &config.coarse.max_range_m},
      {"distinct_distance_m", &config.coarse.distinct_distance_m}, {"fine_voxel_m", &config.scan.fine_voxel_m},
      {"min_scale_m", &config.icp.min_scale_m}, {"capture_m", &config.capture_m}, {"search_radius_m", &config.search_radius_m},
      {"point_spacing_m", &tiles.points.point_spacing_m}, {"normal_radius_m", &tiles.points.normal_radius_m},
      {"max_thickness_m", &tiles.points.max_thickness_m}, {"voxel_size_m", &tiles.points.voxel_size_m},
      {"grid_resolution_m", &tiles.grid.resolution_m}, {"grid_sigma_m", &tiles.grid.sigma_m}};
  for (const auto& setting : settings) {
    const auto eq = setting.find('=');
    const std::string key = setting.substr(0, eq);
    const double value = eq == std::string::npos ? 0.0 : std::stod(setting.substr(eq + 1));
    if (key == "wide_iterations") config.wide_iterations = static_cast<int>(value);
    else if (key == "iterations") config.icp.max_iterations = static_cast<int>(value);
    else if (key == "coarse_points") config.coarse.max_points = static_cast<std::size_t>(value);
    else if (key == "fine_points") config.scan.max_fine_points = static_cast<std::size_t>(value);
    else if (key == "valley_half_steps") config.valley.half_steps = static_cast<int>(value);
    else if (key == "valley_iterations") config.valley.iterations = static_cast<int>(value);
    else if (key == "profile_points") config.profile_points = static_cast<std::size_t>(value);
    else if (key == "max_peak_checks") config.max_peak_checks = static_cast<std::size_t>(value);
    else if (key == "profile_same_valley_peaks") config.profile_same_valley_peaks = value != 0.0;
    else if (knobs.count(key) && knobs[key] && (tile_config || !tileKnob(key))) *knobs[key] = value;
    else throw rivermap::InputError(std::string(tile_config ? "--set" : "--baseline-set") + ": unknown setting '" + key + "'");
    std::printf("%s %s = %g\n", tile_config ? "setting" : "baseline setting", key.c_str(), value);
  }
}

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_relocalization: relocalization of navigation-pass scans against the survey map from perturbed\n"
               "priors (2 m / 10 deg and 10 m / 30 deg), rivermap against PCL's NDT and ICP; success, wrong-ok rate,\n"
               "latency p50/p99, tile load time and memory. One thread."};
  std::string navigation_dir = "out/demo/navigation", survey_dir = "out/demo/survey", map_dir, map_cache, lidar = "vlp32c";
  std::size_t every = 12, max_scans = 100000, outside = 50, kidnapped = 100, pcl_every = 1;
  std::uint64_t seed = 2026;
  std::size_t map_step = 5;
  double ndt_resolution = 3.0, ndt_step = 0.3, icp_distance = 2.0;
  int ndt_iterations = 60, icp_iterations = 50;
  double upload_voxel_m = 0.25;
  bool skip_pcl = false, verbose = false, diagnose = false;
  std::string csv_path;
  std::vector<std::string> settings, baseline_settings;
  bool baseline = false;
  app.add_option("--navigation", navigation_dir, "pass whose scans are relocalized")->capture_default_str();
  app.add_option("--survey", survey_dir, "pass the map is built from (ground truth) when --map is not given")->capture_default_str();
  app.add_option("--map", map_dir, "a map folder (rivermap-map) instead of the ground-truth map of --survey");
  app.add_option("--map-cache", map_cache, "ground-truth map: read its points from this PCD if it exists, else write them there");
  app.add_option("--lidar", lidar, "LiDAR of the passes")->capture_default_str();
  app.add_option("--every", every, "every n-th navigation sweep")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--max-scans", max_scans, "at most this many scans")->capture_default_str();
  app.add_option("--map-step", map_step, "ground-truth map: every n-th survey sweep")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--upload-voxel", upload_voxel_m, "voxel of the uploaded scan (the preprocessor's representatives)")->capture_default_str();
  app.add_option("--outside", outside, "scans with a prior 300 m from every tile")->capture_default_str();
  app.add_option("--kidnapped", kidnapped, "scans with a prior at another scan's pose >= 150 m away")->capture_default_str();
  app.add_option("--seed", seed, "seed of the prior perturbations")->capture_default_str();
  app.add_option("--pcl-every", pcl_every, "PCL on every n-th case only (it is slow)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_flag("--no-pcl", skip_pcl, "skip the PCL baselines");
  app.add_option("--ndt-resolution", ndt_resolution, "PCL NDT voxel [m] (Autoware's default 2 m fails from these priors)")->capture_default_str();
  app.add_option("--ndt-step", ndt_step, "PCL NDT More-Thuente step [m]")->capture_default_str();
  app.add_option("--ndt-iterations", ndt_iterations, "PCL NDT iterations")->capture_default_str();
  app.add_option("--icp-distance", icp_distance, "PCL ICP maximum correspondence distance [m]")->capture_default_str();
  app.add_option("--icp-iterations", icp_iterations, "PCL ICP iterations")->capture_default_str();
  app.add_option("--set", settings, "override a relocalizer setting, e.g. --set wide_iterations=20 (see the list in the source)");
  app.add_flag("--baseline", baseline,
               "also run a baseline relocalizer (default settings plus --baseline-set) on every class A and B case just\n"
               "before the product one, in this process on the same tiles, and print both with the ratio of their times");
  app.add_option("--baseline-set", baseline_settings,
                 "a relocalizer setting of the baseline, e.g. --baseline-set profile_same_valley_peaks=1 (the relocalizer before\n"
                 "2026-12-22); map (tile) settings are not allowed");
  app.add_option("--csv", csv_path, "one line per rivermap case (class, frame, section, status, errors, scores, timings)");
  app.add_flag("-v,--verbose", verbose, "one line per refused or wrong case");
  app.add_flag("--diagnose", diagnose, "with -v: also relocalize wrong cases from the truth with a tight prior");
  CLI11_PARSE(app, argc, argv);
  for (const auto& dir : {navigation_dir, map_dir.empty() ? survey_dir : map_dir})
    if (!std::filesystem::is_directory(dir)) {
      std::fprintf(stderr, "bench_relocalization: folder '%s' not found. Generate the passes first, e.g.\n"
                           "  build/bin/rivermap-sim --scenario tiny -o out/tiny\n", dir.c_str());
      return 2;
    }
  try {
    // The map.
    const auto map_start = Clock::now();
    rivermap::map_store::MapTileConfig tile_config;
    rivermap::relocalization::RelocalizerConfig config;
    applySettings(settings, config, &tile_config);
    rivermap::relocalization::RelocalizerConfig baseline_config;
    applySettings(baseline_settings, baseline_config, nullptr);
    rivermap::relocalization::TileLoadStats load;
    std::vector<Eigen::Vector3f> map_points;
    std::string map_name;
    std::unique_ptr<rivermap::relocalization::InMemoryTiles> tiles;
    if (!map_dir.empty()) {
      tiles = std::make_unique<rivermap::relocalization::InMemoryTiles>(
          rivermap::relocalization::InMemoryTiles::fromMapFolder(map_dir, tile_config, &load));
      const auto manifest = rivermap::map::readMapFolder(map_dir);
      for (const auto& entry : manifest.tiles) {
        const auto points = rivermap::map::readTilePoints(map_dir, entry);
        map_points.insert(map_points.end(), points.begin(), points.end());
      }
      map_name = map_dir;
    } else {
      const auto survey = rivermap::dataset::PassDataset::open(survey_dir);
      rivermap::test::TruthBandMapConfig truth_config;
      truth_config.lidar = lidar;
      truth_config.sweep_step = map_step;
      rivermap::test::TruthBandMap truth_map;
      if (!map_cache.empty() && std::filesystem::exists(map_cache)) {
        for (const auto& p : rivermap::io::readLidarPcd(map_cache)) truth_map.points.emplace_back(p.x, p.y, p.z);
        truth_map.geometry.tile_size_m = truth_config.tile_size_m;
        truth_map.geometry.band_min_z_m = survey.manifest().water_level_m + truth_config.band_above_water_min_m;
        truth_map.geometry.band_max_z_m = survey.manifest().water_level_m + truth_config.band_above_water_max_m;
      } else {
        truth_map = rivermap::test::buildTruthBandMap(survey, truth_config);
        if (!map_cache.empty()) rivermap::io::writeXyzPcd(map_cache, truth_map.points);
      }
      map_points = truth_map.points;
      tiles = std::make_unique<rivermap::relocalization::InMemoryTiles>(
          rivermap::relocalization::InMemoryTiles::fromPoints(map_points, truth_map.geometry, tile_config, &load));
      map_name = survey_dir + " ground truth, every " + std::to_string(map_step) + "th sweep";
    }
    const double map_s = msSince(map_start) / 1e3;
    std::vector<double> tile_ms, tile_mib;
    Eigen::Vector2d tiles_min = Eigen::Vector2d::Constant(1e300), tiles_max = Eigen::Vector2d::Constant(-1e300);
    for (const auto& [key, tile] : tiles->tiles()) {
      tile_ms.push_back(1e3 * tile->buildSeconds());
      tile_mib.push_back(static_cast<double>(tile->memoryBytes()) / (1024.0 * 1024.0));
      tiles_min = tiles_min.cwiseMin(tile->lowerLeft_m());
      tiles_max = tiles_max.cwiseMax(tile->lowerLeft_m() + Eigen::Vector2d::Constant(tile->geometry().tile_size_m));
    }

    // The scans.
    const auto navigation = rivermap::dataset::PassDataset::open(navigation_dir);
    rivermap::test::UploadedScans uploads(navigation, lidar, upload_voxel_m);
    const auto& truth = uploads.truth();
    const auto labels = navigation.manifest().labels.empty() ? std::vector<rivermap::SectionLabel>{} : navigation.labels();
    std::vector<std::vector<Eigen::Vector3d>> scans;
    std::vector<std::size_t> frame_of;
    std::size_t scan_points = 0;
    const auto scans_start = Clock::now();
    for (std::size_t i = 0; i < truth.size() && scans.size() < max_scans; i += every) {
      scans.push_back(uploads.scan(i));
      frame_of.push_back(i);
      scan_points += scans.back().size();
    }
    const double scans_s = msSince(scans_start) / 1e3;
    if (scans.empty()) throw rivermap::InputError(navigation_dir + ": no scans");

    std::printf("bench_relocalization  map %s: %zu tiles of %.0f m, %zu points, band %.2f..%.2f m (built in %.1f s)\n", map_name.c_str(),
                tiles->size(), tiles->geometry().tile_size_m, map_points.size(), tiles->geometry().band_min_z_m,
                tiles->geometry().band_max_z_m, map_s);
    std::printf("scans %s: %zu (every %zu-th of %zu sweeps), %.0f points each (voxel representatives, deskewed), prepared in %.1f s\n",
                navigation_dir.c_str(), scans.size(), every, truth.size(), static_cast<double>(scan_points) / static_cast<double>(scans.size()), scans_s);
    std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB; one thread; seed %llu\n",
                static_cast<unsigned long long>(seed));
    if (!skip_pcl)
      std::printf("PCL: NDT resolution %.1f m, step %.2f, %d iterations; ICP correspondences <= %.1f m, %d iterations\n", ndt_resolution,
                  ndt_step, ndt_iterations, icp_distance, icp_iterations);
    std::printf("tiles: %zu of %zu read from the map's stored search structures (tiles/*.search; for those 'build' is that read)\n",
                load.stored, tiles->size());
    std::printf("tiles: build (point index + likelihood pyramid) p50 %.1f ms, max %.1f ms per tile%s; memory p50 %.2f MiB, max %.2f MiB "
                "per tile, %.1f MiB in all\n",
                percentile(tile_ms, 0.5), percentile(tile_ms, 1.0),
                map_dir.empty() || load.stored == load.tiles
                    ? ""
                    : (", PCD read + checksum " +
                       std::to_string(1e3 * load.read_s / static_cast<double>(std::max<std::size_t>(1, load.tiles - load.stored))).substr(0, 5) +
                       " ms per built tile").c_str(),
                percentile(tile_mib, 0.5), percentile(tile_mib, 1.0), static_cast<double>(tiles->memoryBytes()) / (1024.0 * 1024.0));

    // Cases: the same priors for every method.
    const PriorClass classes[2] = {{"A", 2.0, 10.0 * kDeg}, {"B", 10.0, 30.0 * kDeg}};
    std::mt19937_64 rng(seed);
    std::vector<Case> cases[2];
    for (int c = 0; c < 2; ++c)
      for (std::size_t s = 0; s < scans.size(); ++s)
        cases[c].push_back({s, perturbed(truth[frame_of[s]].T_map_frame, classes[c], rng), covarianceOf(classes[c].max_xy_m, classes[c].max_yaw_rad)});
    std::vector<Case> far_cases, kidnapped_cases;
    for (std::size_t s = 0; s < std::min(outside, scans.size()); ++s) {
      Case k{s, perturbed(truth[frame_of[s]].T_map_frame, classes[1], rng), covarianceOf(10.0, 30.0 * kDeg)};
      k.prior.translation().x() = tiles_min.x() - 300.0 - 10.0 * std::uniform_real_distribution<double>(0, 1)(rng);
      far_cases.push_back(k);
    }
    for (std::size_t s = 0; s < scans.size() && kidnapped_cases.size() < kidnapped; ++s) {
      // Another scan's pose at least 150 m away, tried a few times at random.
      for (int attempt = 0; attempt < 20; ++attempt) {
        const std::size_t other = std::uniform_int_distribution<std::size_t>(0, scans.size() - 1)(rng);
        const Eigen::Isometry3d& there = truth[frame_of[other]].T_map_frame;
        if ((there.translation() - truth[frame_of[s]].T_map_frame.translation()).head<2>().norm() < 150.0) continue;
        kidnapped_cases.push_back({s, perturbed(there, classes[1], rng), covarianceOf(10.0, 30.0 * kDeg)});
        break;
      }
    }

    rivermap::relocalization::Relocalizer relocalizer(*tiles, config);
    const auto request = [&](const Case& k) {
      rivermap::relocalization::RelocalizationRequest r;
      r.scan_sensor = scans[k.scan];
      r.T_map_sensor_prior = k.prior;
      r.prior_covariance = k.covariance;
      r.stamp_s = truth[frame_of[k.scan]].stamp_s;
      return r;
    };
    std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
    if (csv)
      std::fprintf(csv, "class,scan,frame,section,status,h_err_m,yaw_err_deg,err_3d_m,rot_err_deg,coarse_score,second_ratio,inlier_ratio,"
                        "fitness_m,sigma_x_m,sigma_y_m,sigma_yaw_deg,coarse_ms,fine_ms,total_ms,nodes,cost,evidence,second_gap,shift_m,dx_m,dy_m,dyaw_deg,reason\n");
    Tally ours[2], theirs[2];
    std::size_t answered_otherwise[2] = {0, 0};
    rivermap::relocalization::Relocalizer baseline_relocalizer(*tiles, baseline_config);
    std::vector<double> coarse_ms[2], fine_ms[2], nodes[2], yaws[2];
    for (int c = 0; c < 2; ++c)
      for (const Case& k : cases[c]) {
        const auto& gt = truth[frame_of[k.scan]].T_map_frame;
        const std::string section = sectionOf(labels, truth[frame_of[k.scan]].stamp_s);
        rivermap::relocalization::RelocalizationResult before;
        if (baseline) {  // just before the product one: the same case, the same tiles, the machine in the same state
          before = baseline_relocalizer.relocalize(request(k));
          theirs[c].add(before.status == RelocalizationStatus::kOk, toString(before.status), errorsOf(before.T_map_sensor, gt),
                        before.timings.total_ms, section);
        }
        const auto result = relocalizer.relocalize(request(k));
        const Errors e = errorsOf(result.T_map_sensor, gt);
        const bool ok = result.status == RelocalizationStatus::kOk;
        ours[c].add(ok, toString(result.status), e, result.timings.total_ms, section);
        if (baseline && (before.status != result.status || !before.T_map_sensor.isApprox(result.T_map_sensor, 1e-9))) ++answered_otherwise[c];
        coarse_ms[c].push_back(result.timings.coarse_ms);
        nodes[c].push_back(static_cast<double>(result.coarse_nodes));
        yaws[c].push_back(static_cast<double>(result.coarse_yaw_steps));
        fine_ms[c].push_back(result.timings.fine_ms);
        const Eigen::Vector3d in_truth = gt.inverse() * result.T_map_sensor.translation();
        if (csv)
          std::fprintf(csv, "%s,%zu,%zu,%s,%s,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.2f,%.2f,%.2f,%zu,%.1f,%.1f,%.1f,%.2f,%.4f,%.4f,%.4f,\"%s\"\n",
                       classes[c].name, k.scan, frame_of[k.scan], sectionOf(labels, truth[frame_of[k.scan]].stamp_s).c_str(),
                       toString(result.status), e.horizontal_m, e.yaw_rad / kDeg, e.translation_m, e.rotation_rad / kDeg,
                       result.coarse_score, result.second_peak_ratio, result.inlier_ratio, result.fitness_m,
                       std::sqrt(result.covariance(0, 0)), std::sqrt(result.covariance(1, 1)), std::sqrt(result.covariance(5, 5)) / kDeg,
                       result.timings.coarse_ms, result.timings.fine_ms, result.timings.total_ms, result.coarse_nodes, result.cost,
                       result.evidence, std::min(result.valley_second_gap, 9999.0), result.profile_shift_m, in_truth.x(), in_truth.y(),
                       std::remainder(std::atan2(result.T_map_sensor.linear()(1, 0), result.T_map_sensor.linear()(0, 0)) -
                                          std::atan2(gt.linear()(1, 0), gt.linear()(0, 0)), 2 * M_PI) / kDeg,
                       result.reason.c_str());
        if (verbose && (!ok || !withinTolerance(e))) {
          std::printf("  %s scan %zu (frame %zu, %s): %s, error %.3f m / %.3f deg; %s\n", classes[c].name, k.scan, frame_of[k.scan],
                      sectionOf(labels, truth[frame_of[k.scan]].stamp_s).c_str(), toString(result.status), e.horizontal_m,
                      e.yaw_rad / kDeg, result.reason.c_str());
          if (diagnose) {
            Case from_truth = k;
            from_truth.prior = gt;
            from_truth.covariance = covarianceOf(0.05, 0.2 * kDeg);
            const auto again = relocalizer.relocalize(request(from_truth));
            const Errors e2 = errorsOf(again.T_map_sensor, gt);
            const Eigen::Vector3d d = gt.inverse() * result.T_map_sensor.translation();
            const Eigen::Vector3d dc = gt.inverse() * Eigen::Vector3d(result.coarse_peak.x(), result.coarse_peak.y(), gt.translation().z());
            std::printf("      coarse peak in the true sensor frame dx %.3f dy %.3f dyaw %.3f deg\n", dc.x(), dc.y(),
                        std::remainder(result.coarse_peak.z() - std::atan2(gt.linear()(1, 0), gt.linear()(0, 0)), 2 * M_PI) / kDeg);
            std::printf("      result in the true sensor frame dx %.3f dy %.3f, cost %.1f evidence %.1f; from the truth: %s, error %.3f m / %.3f deg, "
                        "cost %.1f evidence %.1f\n", d.x(), d.y(), result.cost, result.evidence,
                        toString(again.status), e2.horizontal_m, e2.yaw_rad / kDeg, again.cost, again.evidence);
          }
        }
      }
    Tally far_tally, kidnapped_tally;
    for (const Case& k : far_cases) {
      const auto result = relocalizer.relocalize(request(k));
      far_tally.add(result.status == RelocalizationStatus::kOk, toString(result.status),
                    errorsOf(result.T_map_sensor, truth[frame_of[k.scan]].T_map_frame), result.timings.total_ms, "outside");
    }
    for (const Case& k : kidnapped_cases) {
      const auto result = relocalizer.relocalize(request(k));
      const Errors e = errorsOf(result.T_map_sensor, truth[frame_of[k.scan]].T_map_frame);
      if (csv)
        std::fprintf(csv, "K,%zu,%zu,kidnapped,%s,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,0,0,0,%.2f,%.2f,%.2f,%zu,%.1f,%.1f,%.1f,%.2f,0,0,0,\"%s\"\n",
                     k.scan, frame_of[k.scan], toString(result.status), e.horizontal_m, e.yaw_rad / kDeg, e.translation_m,
                     e.rotation_rad / kDeg, result.coarse_score, result.second_peak_ratio, result.inlier_ratio, result.fitness_m,
                     result.timings.coarse_ms, result.timings.fine_ms, result.timings.total_ms, result.coarse_nodes, result.cost,
                     result.evidence, std::min(result.valley_second_gap, 9999.0), result.profile_shift_m, result.reason.c_str());
      kidnapped_tally.add(result.status == RelocalizationStatus::kOk, toString(result.status), e, result.timings.total_ms, "kidnapped");
      if (verbose && result.status == RelocalizationStatus::kOk)
        std::printf("  kidnapped scan %zu: ok at %.1f m from the truth; %s\n", k.scan, e.horizontal_m, result.reason.c_str());
    }

    if (csv) std::fclose(csv);

    // PCL on the same points, map and priors.
    Tally ndt_tally[2], icp_tally[2];
    double ndt_target_s = 0.0, icp_target_s = 0.0;
    if (!skip_pcl) {
      pcl::PointCloud<pcl::PointXYZ>::Ptr target(new pcl::PointCloud<pcl::PointXYZ>);
      target->reserve(map_points.size());
      for (const auto& p : map_points) target->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
      ndt.setResolution(static_cast<float>(ndt_resolution));
      ndt.setStepSize(ndt_step);
      ndt.setTransformationEpsilon(0.01);
      ndt.setMaximumIterations(ndt_iterations);
      auto t0 = Clock::now();
      ndt.setInputTarget(target);
      ndt_target_s = msSince(t0) / 1e3;
      pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
      icp.setMaxCorrespondenceDistance(icp_distance);
      icp.setMaximumIterations(icp_iterations);
      icp.setTransformationEpsilon(1e-6);
      icp.setEuclideanFitnessEpsilon(1e-8);
      t0 = Clock::now();
      icp.setInputTarget(target);
      {  // builds the kd-tree now, not inside the first timed align
        pcl::PointCloud<pcl::PointXYZ> warm;
        pcl::PointCloud<pcl::PointXYZ>::Ptr one(new pcl::PointCloud<pcl::PointXYZ>);
        one->push_back(target->front());
        icp.setInputSource(one);
        icp.setMaximumIterations(1);
        icp.align(warm);
        icp.setMaximumIterations(icp_iterations);
      }
      icp_target_s = msSince(t0) / 1e3;
      rivermap::relocalization::ScanSelector selector(config.scan);
      pcl::PointCloud<pcl::PointXYZ> aligned;
      for (int c = 0; c < 2; ++c)
        for (std::size_t n = 0; n < cases[c].size(); n += pcl_every) {
          const Case& k = cases[c][n];
          const auto& gt = truth[frame_of[k.scan]].T_map_frame;
          const std::string section = sectionOf(labels, truth[frame_of[k.scan]].stamp_s);
          selector.select(scans[k.scan], k.prior, tiles->geometry().band_min_z_m, tiles->geometry().band_max_z_m);
          const auto source = toPcl(selector.fine());
          const Eigen::Matrix4f guess = k.prior.matrix().cast<float>();
          auto start = Clock::now();
          ndt.setInputSource(source);
          ndt.align(aligned, guess);
          double ms = msSince(start);
          Eigen::Isometry3d estimate(ndt.getFinalTransformation().cast<double>());
          ndt_tally[c].add(ndt.hasConverged(), ndt.hasConverged() ? "converged" : "not_converged", errorsOf(estimate, gt), ms, section);
          start = Clock::now();
          icp.setInputSource(source);
          icp.align(aligned, guess);
          ms = msSince(start);
          estimate = Eigen::Isometry3d(icp.getFinalTransformation().cast<double>());
          icp_tally[c].add(icp.hasConverged(), icp.hasConverged() ? "converged" : "not_converged", errorsOf(estimate, gt), ms, section);
        }
    }

    std::printf("\nsuccess: ok and horizontal error <= 5 cm and yaw error <= 0.2 deg; strict: 3D <= 5 cm and rotation <= 0.2 deg;\n"
                "wrong-ok: ok outside the success tolerance (gross: > 0.3 m or > 1 deg); errors and latency over the ok ones / all\n\n");
    std::printf("%-22s %-6s %6s %8s %8s %8s %6s %9s %9s %8s %8s  %s\n", "method", "class", "cases", "success%", "strict%", "wrong-ok%",
                "gross", "h err m", "yaw deg", "p50 ms", "p99 ms", "statuses");
    for (int c = 0; c < 2; ++c) printRow("rivermap", classes[c].name, ours[c]);
    if (baseline)
      for (int c = 0; c < 2; ++c) printRow("rivermap (baseline)", classes[c].name, theirs[c]);
    if (!skip_pcl)
      for (int c = 0; c < 2; ++c) {
        printRow("PCL NDT", classes[c].name, ndt_tally[c]);
        printRow("PCL ICP", classes[c].name, icp_tally[c]);
      }
    printRow("rivermap (outside)", "B", far_tally);
    printRow("rivermap (kidnapped)", "B", kidnapped_tally);

    std::printf("\nrivermap stage latency p50 / p99 [ms]:");
    for (int c = 0; c < 2; ++c)
      std::printf("  %s coarse %.2f / %.2f, fine %.2f / %.2f (yaw steps p50 %.0f, nodes p50 %.0f p99 %.0f);", classes[c].name,
                  percentile(coarse_ms[c], 0.5), percentile(coarse_ms[c], 0.99), percentile(fine_ms[c], 0.5), percentile(fine_ms[c], 0.99),
                  percentile(yaws[c], 0.5), percentile(nodes[c], 0.5), percentile(nodes[c], 0.99));
    std::printf("\nrivermap success by section [%%]:");
    for (int c = 0; c < 2; ++c) {
      std::printf("  %s:", classes[c].name);
      for (const auto& [section, counts] : ours[c].by_section)
        std::printf(" %s %.1f (%zu)", section.c_str(), 100.0 * static_cast<double>(counts.first) / static_cast<double>(counts.second), counts.second);
    }
    std::printf("\n");
    if (!skip_pcl) {
      std::printf("PCL targets (whole map, once): NDT %.2f s, ICP kd-tree %.2f s; PCL ran on every %zu-th case\n", ndt_target_s,
                  icp_target_s, pcl_every);
      for (int c = 0; c < 2; ++c)
        std::printf("ratio class %s: rivermap success %.1f%% vs NDT %.1f%% / ICP %.1f%%; p50 latency NDT %.1fx, ICP %.1fx rivermap's\n",
                    classes[c].name, pct(ours[c].success, ours[c].cases), pct(ndt_tally[c].success, ndt_tally[c].cases),
                    pct(icp_tally[c].success, icp_tally[c].cases),
                    percentile(ndt_tally[c].ms, 0.5) / std::max(1e-9, percentile(ours[c].ms, 0.5)),
                    percentile(icp_tally[c].ms, 0.5) / std::max(1e-9, percentile(ours[c].ms, 0.5)));
    }
    if (baseline)
      for (int c = 0; c < 2; ++c)
        std::printf("baseline class %s: mean %.1f ms vs rivermap %.1f ms, ratio rivermap / baseline %.3f (p50 %.3f); %zu of %zu cases "
                    "answered otherwise (status or pose)\n", classes[c].name, mean(theirs[c].ms), mean(ours[c].ms),
                    mean(ours[c].ms) / std::max(1e-9, mean(theirs[c].ms)),
                    percentile(ours[c].ms, 0.5) / std::max(1e-9, percentile(theirs[c].ms, 0.5)), answered_otherwise[c], ours[c].cases);
    std::printf("peak resident memory %.0f MiB\n", peakMiB());
    const bool outside_ok = far_tally.statuses["no_map"] == far_tally.cases;
    return outside_ok && ours[0].gross_ok + ours[1].gross_ok + kidnapped_tally.ok == 0 ? 0 : 1;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "bench_relocalization: %s\n", error.what());
    return 1;
  }
}
