// rivermap-odometry: runs the scan-matching odometry over a dataset pass and writes a TUM trajectory and a
// per-frame log (mode, degeneracy, inliers, timings).
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "client/odometry/lidar_odometry.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/tum_trajectory.hpp"

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // keep sweep buffers in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"rivermap-odometry: LiDAR scan-matching odometry (LMedS ICP against a local voxel map) over a\n"
               "dataset pass (docs/dataset-format.md). Writes T_map_lidar per sweep as TUM and a per-frame CSV log."};
  std::string pass_dir, lidar = "vlp32c", out = "odometry.tum", log_path, metric = "point-to-point";
  std::size_t max_frames = 0, first_frame = 0;
  bool start_at_truth = true, band = false, no_remap = false, level = true;
  int sampled_points = 1500;
  app.add_option("pass", pass_dir, "dataset pass folder")->required();
  app.add_option("--lidar", lidar, "which LiDAR of the pass")->capture_default_str();
  app.add_option("-o,--out", out, "TUM trajectory to write")->capture_default_str();
  app.add_option("--log", log_path, "per-frame CSV log to write (default: <out>.csv)");
  app.add_option("--metric", metric, "point-to-point or point-to-plane")->capture_default_str()
      ->check(CLI::IsMember({"point-to-point", "point-to-plane"}));
  app.add_option("--first", first_frame, "first frame index");
  app.add_option("--frames", max_frames, "number of frames (0: all)");
  app.add_flag("!--no-truth-start", start_at_truth, "start at identity instead of the ground-truth first pose");
  app.add_flag("!--no-level", level, "no water-level prior (height and tilt of a floating boat)");
  app.add_flag("--no-remap", no_remap, "do not hold degenerate directions at the initial guess");
  app.add_option("--points", sampled_points, "points sampled per sweep for matching")->capture_default_str();
  app.add_flag("--height-band", band, "match only points within -0.5..0.5 m of the sensor (the paper's band)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto pass = rivermap::dataset::PassDataset::open(pass_dir);
    const auto& frames = pass.frames(lidar);
    rivermap::odometry::OdometryConfig config;
    config.icp.metric = metric == "point-to-plane" ? rivermap::odometry::IcpMetric::kPointToPlane
                                                   : rivermap::odometry::IcpMetric::kPointToPoint;
    config.preprocess.use_height_band = band;
    config.preprocess.max_sampled_points = sampled_points;
    config.icp.remap_degenerate = !no_remap;
    config.icp.level_prior = level;
    config.icp.level_height_m = pass.manifest().water_level_m + pass.manifest().lidar(lidar).T_body_sensor.translation().z();
    config.sweep_duration_s = 1.0 / pass.manifest().lidar(lidar).rate_hz;
    rivermap::odometry::LidarOdometry odometry(config);
    if (start_at_truth && !pass.manifest().lidar(lidar).ground_truth.empty()) {
      const auto truth = pass.lidarGroundTruth(lidar);
      if (first_frame + 1 < truth.size())
        odometry.reset(truth[first_frame].T_map_frame,
                       truth[first_frame].T_map_frame.inverse() * truth[first_frame + 1].T_map_frame);
    }
    const std::size_t end = max_frames ? std::min(frames.size(), first_frame + max_frames) : frames.size();
    rivermap::Trajectory trajectory;
    rivermap::io::AtomicFile log(log_path.empty() ? out + ".csv" : log_path);
    log.stream() << "stamp_s,points,sampled,correspondences,inliers,inlier_ratio,rmse_m,scale_m,iterations,"
                    "degenerate_x,degenerate_y,degenerate_z,degenerate_roll,degenerate_pitch,degenerate_yaw,"
                    "preprocess_ms,register_ms,map_ms\n";
    rivermap::io::LidarCloud cloud;
    double total_ms = 0.0;
    for (std::size_t i = first_frame; i < end; ++i) {
      pass.loadFrame(lidar, i, cloud);
      const auto e = odometry.process(cloud, frames[i].stamp_s);
      trajectory.push_back({e.stamp_s, e.T_map_lidar});
      total_ms += e.preprocess_ms + e.register_ms + e.map_ms;
      char line[512];
      const auto& d = e.icp.degeneracy.axis_degenerate;
      std::snprintf(line, sizeof(line), "%.6f,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.3f\n",
                    e.stamp_s, e.preprocess.input, e.preprocess.sampled, e.icp.correspondences, e.icp.inliers,
                    e.icp.inlier_ratio, e.icp.rmse_m, e.icp.robust_scale_m, e.icp.iterations, d[0], d[1], d[2], d[3],
                    d[4], d[5], e.preprocess_ms, e.register_ms, e.map_ms);
      log.stream() << line;
      if ((i - first_frame) % 200 == 0)
        std::fprintf(stderr, "\r  frame %zu / %zu", i - first_frame, end - first_frame);
    }
    std::fprintf(stderr, "\r  %zu frames, %.2f ms per frame (%.0f frames/s)\n", end - first_frame,
                 total_ms / static_cast<double>(std::max<std::size_t>(1, end - first_frame)),
                 1e3 * static_cast<double>(end - first_frame) / std::max(1e-9, total_ms));
    rivermap::io::writeTum(out, trajectory);
    log.commit();
    return 0;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-odometry: %s\n", error.what());
    return 1;
  }
}
