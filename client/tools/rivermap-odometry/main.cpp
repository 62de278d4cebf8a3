// rivermap-odometry: runs the scan-matching odometry over a dataset pass, as conventional SLAM or as
// GNSS/SLAM, and writes the trajectories (TUM) and a per-frame log (mode, degeneracy, inliers, timings).
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "client/pipeline/frame_log.hpp"
#include "client/pipeline/pass_odometry.hpp"
#include "client/positioning/least_squares_adjustment.hpp"
#include "client/positioning/offline_trajectory.hpp"
#include "client/positioning/seamless_estimator.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/io/tum_trajectory.hpp"

namespace {

// The paper's Table 3 in our terms: mean and median, per section kind, of each sweep's ICP inlier residual
// RMS (the metric in use) against the local map.
void printResidualTable(const rivermap::dataset::PassDataset& pass, const rivermap::pipeline::PassOdometryResult& result) {
  if (pass.manifest().labels.empty()) return;
  const auto labels = pass.labels();
  if (labels.empty()) return;
  std::map<std::string, std::vector<double>> by_section;
  for (const auto& f : result.frames) {
    if (!f.estimate.matched) continue;
    const auto& label = rivermap::io::labelAt(labels, f.stamp_s);
    by_section[std::string(rivermap::toString(label.cover))].push_back(f.estimate.icp.rmse_m);
    if (label.monotonous_wall) by_section["monotonous_wall"].push_back(f.estimate.icp.rmse_m);
    by_section["all"].push_back(f.estimate.icp.rmse_m);
  }
  std::printf("%-16s %8s %10s %10s   (ICP inlier residual RMS per sweep [m])\n", "section", "sweeps", "mean", "median");
  for (const char* name : {"all", "open_sky", "short_cover", "long_cover", "monotonous_wall"}) {
    auto& values = by_section[name];
    if (values.empty()) continue;
    double sum = 0.0;
    for (double v : values) sum += v;
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
    std::printf("%-16s %8zu %10.4f %10.4f\n", name, values.size(), sum / static_cast<double>(values.size()), values[values.size() / 2]);
  }
}

void printWaterLevel(const rivermap::pipeline::PassWaterLevel& w) {
  if (w.start)
    std::printf("water level: %.3f m from %zu FIX sweeps at the start (spread %.3f m per sweep)", w.start->level_m,
                w.start->samples, w.start->spread_m);
  else
    std::printf("water level: not measured at the start");
  if (w.pass)
    std::printf(", %.3f m over %zu FIX sweeps of the run (%+.1f cm/h)", w.pass->level_m, w.pass->samples,
                100.0 * w.pass->change_m_per_h);
  std::printf("; gauge %.3f m; the level prior took %.3f m\n", w.gauge_m, w.used_m);
}

/// Stretches [first, last] stamp where `flagged(i)` holds for consecutive indices, as "a-b s" after `t0`.
template <typename Flag, typename Stamp>
std::string stretches(std::size_t count, Flag flagged, Stamp stamp, double t0) {
  std::string out;
  int shown = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (!flagged(i)) continue;
    std::size_t j = i;
    while (j + 1 < count && flagged(j + 1)) ++j;
    char text[48];
    std::snprintf(text, sizeof text, " %.1f-%.1f", stamp(i) - t0, stamp(j) - t0);
    if (shown++ < 8) out += text;
    i = j;
  }
  if (shown > 8) out += " (+" + std::to_string(shown - 8) + " more)";
  return out.empty() ? " none" : out;
}

/// What the adjustment left out: the FIX it judged wrong and the odometry edges it let go (robust weight
/// below 0.1), as stretches in seconds from the first sweep.
void printAdjustmentSummary(const rivermap::positioning::LeastSquaresResult& lsq,
                            const rivermap::positioning::OdometryTrajectory& odometry,
                            const std::vector<rivermap::positioning::GnssObservation>& gnss) {
  const double t0 = odometry.front().stamp_s;
  std::size_t rejected = 0, let_go = 0;
  for (bool r : lsq.rejected_fix) rejected += r;
  for (double w : lsq.odometry_weight) let_go += w < 0.1;
  std::printf("least squares: %zu nodes, %zu GNSS epochs used, %d iterations, scale bias %.4f\n", lsq.nodes,
              lsq.gnss_used, lsq.iterations, lsq.scale_bias);
  std::printf("  FIX judged wrong: %zu epochs, at [s]%s\n", rejected,
              stretches(gnss.size(), [&](std::size_t i) { return bool(lsq.rejected_fix[i]); },
                        [&](std::size_t i) { return gnss[i].stamp_s; }, t0).c_str());
  const std::size_t every = lsq.nodes > 1 ? (odometry.size() - 1) / (lsq.nodes - 1) : 1;
  std::printf("  odometry edges let go (a slipped match): %zu, at [s]%s\n", let_go,
              stretches(lsq.odometry_weight.size(), [&](std::size_t k) { return lsq.odometry_weight[k] < 0.1; },
                        [&](std::size_t k) { return odometry[std::min(k * every, odometry.size() - 1)].stamp_s; }, t0).c_str());
}

/// The offline and online estimates start from the poses in the odom frame: the map-frame trajectory jumps
/// wherever GNSS re-anchors it after a cover, and an adjustment would take those jumps for motion.
/// `edges`: the scan matching's per-edge information for the least squares (empty: its sigmas alone).
void writeOfflineTrajectories(const rivermap::positioning::OdometryTrajectory& odometry,
                              const rivermap::pipeline::PassOdometryResult& inputs,
                              const rivermap::positioning::EdgeCovariance& edges, const std::string& paper_out,
                              const std::string& adjusted_out, const std::string& online_out) {
  namespace positioning = rivermap::positioning;
  if (!paper_out.empty())
    rivermap::io::writeTum(paper_out, positioning::paperOfflineTrajectory(odometry, inputs.gnss, inputs.extrinsics).poses);
  if (!adjusted_out.empty()) {
    positioning::LeastSquaresSettings settings;
    settings.edge_covariance = edges;
    const positioning::LeastSquaresResult lsq = positioning::adjustLeastSquares(odometry, inputs.gnss, inputs.extrinsics, settings);
    rivermap::io::writeTum(adjusted_out, lsq.poses);
    printAdjustmentSummary(lsq, odometry, inputs.gnss);
  }
  if (!online_out.empty())
    rivermap::io::writeTum(online_out, positioning::runSeamless(odometry, inputs.gnss, inputs.extrinsics).poses);
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // keep sweep buffers in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "rivermap-odometry: LiDAR scan-matching odometry (LMedS ICP against a local voxel map) over a dataset pass\n"
      "(docs/dataset-format.md). --mode gnss-slam seeds every sweep bracketed by RTK FIX epochs with the antenna\n"
      "position through the lever arm (the paper's GNSS/SLAM); --mode conventional uses GNSS only for the start.\n"
      "Writes T_map_lidar per sweep as TUM, a per-frame CSV log, and optionally the offline trajectories\n"
      "(paper: short covers interpolated, long covers as traverses; least squares over the pass) and the online\n"
      "seamless estimate. Score them with rivermap-eval."};
  std::string pass_dir, out = "odometry.tum", log_path, metric = "point-to-plane", mode = "gnss-slam";
  std::string paper_out, adjusted_out, online_out, odom_out, from_odometry;
  rivermap::pipeline::PassOdometryConfig config;
  bool band = false, no_remap = false, level = true;
  app.add_option("pass", pass_dir, "dataset pass folder")->required();
  app.add_option("--lidar", config.lidar, "which LiDAR of the pass")->capture_default_str();
  app.add_option("--mode", mode, "gnss-slam or conventional")->capture_default_str()
      ->check(CLI::IsMember({"gnss-slam", "conventional"}));
  app.add_option("--metric", metric, "point-to-plane, or point-to-point (the paper's choice; less accurate here)")->capture_default_str()
      ->check(CLI::IsMember({"point-to-point", "point-to-plane"}));
  app.add_option("-o,--out", out, "TUM trajectory of the scan matching")->capture_default_str();
  app.add_option("--log", log_path,
                 "per-frame CSV log (default: <out>.csv); with --from-odometry, the same run's log to read each\n"
                 "sweep's match sigmas from (without it the least squares uses its hand-set sigmas alone)");
  app.add_option("--paper", paper_out, "also write the paper's offline trajectory (interpolation + traverse)");
  app.add_option("--adjusted", adjusted_out, "also write the least-squares adjusted trajectory");
  app.add_option("--online", online_out, "also write the online seamless estimate");
  app.add_option("--odom", odom_out,
                 "also write the poses in the odom frame (no re-anchoring jumps after covers): the odometry that\n"
                 "the offline and online estimates start from");
  app.add_option("--from-odometry", from_odometry,
                 "skip the scan matching: read that odometry (an --odom TUM of this pass) and write only\n"
                 "--paper / --adjusted / --online (give the run's --log for the same least squares); the pass's\n"
                 "manifest and GNSS log suffice, its sweeps may be gone")->check(CLI::ExistingFile);
  app.add_option("--first", config.first_frame, "first frame index");
  app.add_option("--frames", config.max_frames, "number of frames (0: all)");
  app.add_option("--points", config.odometry.preprocess.max_sampled_points, "points sampled per sweep")->capture_default_str();
  app.add_option("--sampling-seed", config.odometry.preprocess.sampling_seed, "seed of the uniform sampling (to measure the spread of results; 0 is the same as 1)");
  app.add_flag("--height-band", band, "match only points within -0.5..0.5 m of the sensor (the paper's band)");
  app.add_flag("--no-remap", no_remap, "do not hold degenerate directions at the prior");
  bool point_pairs = false;
  app.add_flag("--point-pairs", point_pairs,
               "point-to-plane: also match map points without a plane point-to-point (off by default: against a local map "
               "they pull towards zero motion along walls)");
  app.add_flag("--no-gnss", config.ignore_gnss,
               "--mode conventional: leave the pass's GNSS out (a local frame at the first sweep; the sensor's motion\n"
               "found by the scans), as for a capture without a receiver");
  bool match_information = true;
  app.add_flag("!--no-match-information", match_information,
               "--adjusted: weigh the odometry edges by the hand-set sigmas alone, not also by each sweep's match\n"
               "(its ICP sigmas, tight across a bank, loose along a bare one; docs/odometry.md)");
  std::optional<double> gauge_water_level;
  app.add_option("--gauge-water-level", gauge_water_level,
                 "the water level's map z from a gauge [m], instead of the manifest's: used only where the pass\n"
                 "cannot measure its own (no FIX at the start, no water seen); e.g. to check a wrong gauge changes nothing");
  bool measure_water = true;
  app.add_flag("!--no-water-measure", measure_water,
               "take the gauge's water level (manifest or --gauge-water-level) instead of measuring it from the\n"
               "first FIX sweeps' water plane (docs/odometry.md, \"Water level\")");
  app.add_flag("!--no-level", level, "no water-level prior and no water plane (height and tilt of a floating boat; docs/odometry.md)");
  CLI11_PARSE(app, argc, argv);
  try {
    config.mode = mode == "conventional" ? rivermap::pipeline::Mode::kConventional : rivermap::pipeline::Mode::kGnssSlam;
    config.odometry.icp.metric = metric == "point-to-plane" ? rivermap::registration::IcpMetric::kPointToPlane
                                                            : rivermap::registration::IcpMetric::kPointToPoint;
    config.odometry.preprocess.use_height_band = band;
    config.odometry.icp.remap_degenerate = !no_remap;
    config.odometry.icp.planes_only = !point_pairs;
    config.level_prior = level;
    config.measure_water_level = measure_water;
    config.gauge_water_level_m = gauge_water_level;
    if (!from_odometry.empty()) {  // the manifest and the GNSS log suffice: the sweeps may be gone
      rivermap::pipeline::PassOdometryResult inputs;
      const std::filesystem::path folder(pass_dir);
      rivermap::pipeline::loadPassGnss(rivermap::dataset::readManifest(folder / "manifest.json"), folder, config.lidar, inputs);
      const auto odometry = rivermap::pipeline::asOdometry(rivermap::io::readTum(from_odometry));
      rivermap::positioning::EdgeCovariance edges;
      if (match_information && !log_path.empty())
        edges = rivermap::positioning::matchEdgeCovariance(rivermap::pipeline::readMatchSigmas(log_path, odometry));
      else if (match_information && !adjusted_out.empty())
        std::fprintf(stderr, "note: no --log given: the least squares uses its sigmas alone, not the matches'\n");
      writeOfflineTrajectories(odometry, inputs, edges, paper_out, adjusted_out, online_out);
      return 0;
    }
    const auto pass = rivermap::dataset::PassDataset::open(pass_dir);
    const auto result = rivermap::pipeline::runPassOdometry(pass, config, [](std::size_t done, std::size_t total) {
      if (done % 200 == 0 || done == total) std::fprintf(stderr, "\r  frame %zu / %zu", done, total);
    });
    const std::size_t n = result.frames.size();
    std::fprintf(stderr, "\n  %zu frames, %.2f ms per frame (%.0f frames/s)\n", n, result.total_ms / static_cast<double>(std::max<std::size_t>(1, n)),
                 1e3 * static_cast<double>(n) / std::max(1e-9, result.total_ms));
    printResidualTable(pass, result);
    printWaterLevel(result.water_level);
    rivermap::io::writeTum(out, result.trajectory);
    rivermap::pipeline::writeFrameLog(log_path.empty() ? out + ".csv" : log_path, result);
    if (!odom_out.empty()) rivermap::io::writeTum(odom_out, result.odom);
    rivermap::positioning::EdgeCovariance edges;
    if (match_information) edges = rivermap::positioning::matchEdgeCovariance(rivermap::pipeline::matchSigmas(result));
    writeOfflineTrajectories(rivermap::pipeline::asOdometry(result.odom), result, edges, paper_out, adjusted_out, online_out);
    return 0;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-odometry: %s\n", error.what());
    return 1;
  }
}
