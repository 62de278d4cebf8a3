// rivermap-client: the onboard client on a recorded pass. Replays the pass at sensor rate (or faster),
// runs the GNSS/SLAM odometry sweep by sweep, uploads every N-th sweep downsampled with its prior to the
// shore server over DDS, applies the corrections by their scan time, keeps sailing when the server is
// gone, fetches the map tiles around it that it lacks, and writes its TUM trajectory and a log.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <thread>

#include "client/link/shore_link.hpp"
#include "client/link/tile_cache.hpp"
#include "client/pipeline/online_localizer.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/scan_codec.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/map/tile_id.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

double steadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Upload {
  double sent_s = 0.0;  // steady clock
  double scan_stamp_s = 0.0;
};

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

const char* statusName(rivermap_msg_CorrectionStatus status) {
  switch (status) {
    case rivermap_msg_CORRECTION_OK: return "ok";
    case rivermap_msg_CORRECTION_DEGENERATE: return "degenerate";
    case rivermap_msg_CORRECTION_NO_MAP: return "no_map";
    case rivermap_msg_CORRECTION_FAILED: return "failed";
    case rivermap_msg_CORRECTION_REJECTED: return "rejected";
    case rivermap_msg_CORRECTION_BUSY: return "busy";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // sweep buffers stay in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "rivermap-client: the onboard client on a recorded pass (docs/dataset-format.md). Replays the sweeps at\n"
      "sensor rate (--rate 1) or faster (--rate 0: as fast as the odometry runs), runs the GNSS/SLAM odometry,\n"
      "and every --every sweeps uploads the downsampled sweep with its prior pose to rivermap-server over DDS\n"
      "(docs/dds-topics.md). Corrections are applied by their scan time (delay compensation); one that\n"
      "disagrees with the boat's own estimate beyond both covariances is refused. Without a server the boat\n"
      "keeps sailing on its odometry and is corrected again once the server answers. Writes the boat's TUM\n"
      "trajectory (T_map_lidar per sweep), a CSV of every correction, and prints a summary."};
  rivermap::pipeline::OnlineLocalizerConfig config;
  config.pass.odometry.icp.metric = rivermap::registration::IcpMetric::kPointToPlane;
  std::string pass_dir, out = "client.tum", log_path, profile, boat_id = "boat-1", tile_dir;
  int domain = 0;
  std::size_t every = 100, first = 0, frames = 0, max_points = 8000;
  double rate = 1.0, voxel_m = 0.25, tile_radius_m = 150.0, wait_server_s = 0.0;
  bool quiet = false;
  app.add_option("pass", pass_dir, "dataset pass folder")->required();
  app.add_option("--boat-id", boat_id, "this boat's id (the key of its DDS samples)")->capture_default_str();
  app.add_option("--dds-profile", profile, "Cyclone DDS profile (deploy/dds/*.xml)");
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--every", every, "upload every N-th sweep (the paper relocalizes every 10 s)")->capture_default_str();
  app.add_option("--rate", rate, "replay speed: 1 = sensor rate, 2 = twice as fast, 0 = as fast as possible")
      ->capture_default_str();
  app.add_option("--lidar", config.pass.lidar, "which LiDAR of the pass")->capture_default_str();
  app.add_option("--first", first, "first sweep index");
  app.add_option("--frames", frames, "number of sweeps (0: to the end)");
  app.add_option("--upload-voxel", voxel_m, "voxel of the uploaded scan [m]")->capture_default_str();
  app.add_option("--upload-points", max_points, "at most this many points per upload")->capture_default_str();
  app.add_option("--tiles", tile_dir, "local tile cache folder: fetch the map tiles around the boat into it");
  app.add_option("--tile-radius", tile_radius_m, "radius of the tiles fetched around the boat [m]")->capture_default_str();
  app.add_option("--wait-server", wait_server_s, "wait up to this long for the server's status before sailing [s]");
  app.add_option("-o,--out", out, "TUM trajectory of the boat")->capture_default_str();
  app.add_option("--log", log_path, "CSV of the corrections (default: <out>.corrections.csv)");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  if (log_path.empty()) log_path = out + ".corrections.csv";

  try {
    config.pass.first_frame = first;
    const auto pass = rivermap::dataset::PassDataset::open(pass_dir);
    rivermap::pipeline::OnlineLocalizer localizer(rivermap::pipeline::boatSetupOf(pass, config.pass.lidar), config);
    const auto gnss = rivermap::positioning::toObservations(rivermap::nmea::readNmeaLog(pass.resolve(pass.manifest().gnss.log)),
                                                            rivermap::geo::MapProjection(pass.manifest().projection));
    std::size_t next_gnss = 0;
    rivermap::link::ShoreLinkConfig link_config;
    link_config.boat_id = boat_id;
    link_config.domain_id = static_cast<dds_domainid_t>(domain);
    if (!profile.empty()) link_config.dds_profile_xml = rivermap::dds::loadProfile(profile);
    rivermap::link::ShoreLink link(link_config);
    std::unique_ptr<rivermap::link::TileCache> tiles;
    if (!tile_dir.empty()) tiles = std::make_unique<rivermap::link::TileCache>(tile_dir);
    if (wait_server_s > 0.0) {
      const double until = steadySeconds() + wait_server_s;
      while (link.secondsSinceServerStatus() < 0.0 && steadySeconds() < until && !g_stop.load())
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (link.secondsSinceServerStatus() < 0.0 && !quiet)
        std::fprintf(stderr, "rivermap-client %s: no server within %.0f s, sailing on without it\n", boat_id.c_str(), wait_server_s);
    }

    const auto& sweeps = pass.frames(config.pass.lidar);
    const std::size_t begin = std::min(first, sweeps.size());
    const std::size_t end = frames ? std::min(sweeps.size(), begin + frames) : sweeps.size();
    rivermap::Trajectory trajectory;
    trajectory.reserve(end - begin);
    // Per sweep: how it was placed and where the odom frame sat in the map (for replaying a run afterwards).
    rivermap::io::AtomicFile sweep_log(out + ".sweeps.csv");
    sweep_log.stream() << "stamp_s,mode,x_m,y_m,z_m,yaw_deg,map_from_odom_x_m,map_from_odom_y_m,map_from_odom_yaw_deg,"
                          "inliers,rmse_m\n";
    rivermap::io::AtomicFile log(log_path);
    log.stream() << "request_id,scan_stamp_s,latency_ms,server_ms,status,verdict,mahalanobis2,fitness_m,inlier_ratio,"
                    "correction_m,received_s,x_m,y_m,z_m,yaw_deg,reason\n";
    std::map<std::uint32_t, Upload> uploads;
    std::map<std::string, std::size_t> by_status;
    std::vector<double> latencies_ms, server_ms;
    double matching_ms = 0.0;  // the odometry's scan matching (preprocess, register, map) over all sweeps
    std::size_t applied = 0, refused = 0, sent = 0, upload_bytes = 0, upload_failures = 0;
    std::uint32_t request_id = 0, tile_request_id = 0;
    rivermap::io::LidarCloud cloud;
    std::vector<Eigen::Vector3d> scan;
    std::optional<rivermap::map::TileId> last_tile;
    double tile_size_m = 0.0, next_status_s = 0.0, next_tile_request_s = 0.0;
    const double replay_start_s = steadySeconds();
    const double first_stamp_s = sweeps[begin].stamp_s;

    for (std::size_t i = begin; i < end && !g_stop.load(); ++i) {
      if (rate > 0.0) {  // replay at the requested speed
        const double due_s = replay_start_s + (sweeps[i].stamp_s - first_stamp_s) / rate;
        const double wait_s = due_s - steadySeconds();
        if (wait_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
      }
      // The GNSS epochs the boat has received by the end of this sweep.
      const double sweep_end_s = sweeps[i].stamp_s + 1.0 / pass.manifest().lidar(config.pass.lidar).rate_hz;
      for (; next_gnss < gnss.size() && gnss[next_gnss].stamp_s <= sweep_end_s; ++next_gnss) localizer.addGnss(gnss[next_gnss]);
      pass.loadFrame(config.pass.lidar, i, cloud);
      const auto placed = localizer.step(cloud, sweeps[i].stamp_s);
      if (!placed) continue;  // no FIX baseline yet
      const auto& step = *placed;
      trajectory.push_back({step.stamp_s, step.T_map_lidar});
      {
        const Eigen::Isometry3d& T_map_odom = localizer.corrector().T_map_odom();
        char line[256];
        std::snprintf(line, sizeof(line), "%.6f,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu,%.4f\n", step.stamp_s,
                      step.seeded_by_gnss ? "gnss" : step.float_guarded ? "float" : step.fix_refused ? "fix_refused" : "odometry", step.T_map_lidar.translation().x(),
                      step.T_map_lidar.translation().y(), step.T_map_lidar.translation().z(),
                      rivermap::positioning::yawOf(step.T_map_lidar.linear()) * 180.0 / M_PI,
                      T_map_odom.translation().x(), T_map_odom.translation().y(),
                      rivermap::positioning::yawOf(T_map_odom.linear()) * 180.0 / M_PI,
                      step.estimate.icp.inliers, step.estimate.icp.rmse_m);
        sweep_log.stream() << line;
      }
      matching_ms += step.estimate.preprocess_ms + step.estimate.register_ms + step.estimate.map_ms;

      if (trajectory.size() % every == 1 || every == 1) {  // from the first placed sweep on
        rivermap::dds::downsampleForUpload(localizer.lastDeskewed(), voxel_m, max_points, scan);
        std::size_t bytes = 0;
        if (!scan.empty() && link.upload(++request_id, step.stamp_s, step.T_map_lidar, localizer.covarianceAt(step.stamp_s),
                                         scan, &bytes)) {
          uploads[request_id] = {steadySeconds(), step.stamp_s};
          ++sent;
          upload_bytes += bytes;
        } else if (!scan.empty()) {
          ++upload_failures;
        }
      }

      for (const auto& c : link.takeCorrections()) {
        const auto found = uploads.find(c.request_id);
        const double latency_ms = found == uploads.end() ? -1.0 : 1e3 * (steadySeconds() - found->second.sent_s);
        if (found != uploads.end()) {
          latencies_ms.push_back(latency_ms);
          uploads.erase(found);
        }
        if (c.status != rivermap_msg_CORRECTION_REJECTED && c.status != rivermap_msg_CORRECTION_BUSY)
          server_ms.push_back(c.processing_ms);
        ++by_status[statusName(c.status)];
        const char* verdict = "not applied";
        double d2 = 0.0, shift_m = 0.0;
        // Degenerate answers still pin the directions the scan sees; their covariance leaves the others to
        // the boat (the Kalman update of MapCorrector weighs each axis).
        if (c.status == rivermap_msg_CORRECTION_OK || c.status == rivermap_msg_CORRECTION_DEGENERATE) {
          const Eigen::Isometry3d T_map_odom_before = localizer.corrector().T_map_odom();
          const auto v = localizer.corrector().apply(c.scan_stamp_s, c.T_map_sensor, c.covariance, &d2);
          verdict = rivermap::positioning::toString(v);
          // How far the boat's current pose moved.
          const Eigen::Isometry3d moved = localizer.corrector().T_map_odom() * T_map_odom_before.inverse() * step.T_map_lidar;
          shift_m = (moved.translation() - step.T_map_lidar.translation()).norm();
          (v == rivermap::positioning::CorrectionVerdict::kApplied ? applied : refused)++;
        }
        char line[768];
        const Eigen::Vector3d& t = c.T_map_sensor.translation();
        const double yaw_deg = std::atan2(c.T_map_sensor.linear()(1, 0), c.T_map_sensor.linear()(0, 0)) * 180.0 / M_PI;
        std::snprintf(line, sizeof(line), "%u,%.6f,%.2f,%.2f,%s,%s,%.3f,%.4f,%.3f,%.4f,%.3f,%.4f,%.4f,%.4f,%.3f,\"%s\"\n",
                      c.request_id, c.scan_stamp_s, latency_ms, c.processing_ms, statusName(c.status), verdict, d2,
                      c.fitness_m, c.inlier_ratio, shift_m, steadySeconds() - replay_start_s, t.x(), t.y(), t.z(), yaw_deg,
                      c.reason.c_str());
        log.stream() << line;
      }

      const double now_s = steadySeconds();
      if (tiles) {
        if (auto catalog = link.takeCatalog()) tile_size_m = catalog->tile_size_m;
        link.takeChunks([&](const rivermap_msg_TileChunk& chunk) { tiles->accept(chunk); });
        for (const auto& error : tiles->takeErrors()) std::fprintf(stderr, "rivermap-client %s: tile refused: %s\n", boat_id.c_str(), error.c_str());
        if (tile_size_m > 0.0) {
          const auto here = rivermap::map::tileOf(step.T_map_lidar.translation().x(), step.T_map_lidar.translation().y(), tile_size_m);
          // Ask when entering a new tile, and again now and then in case an answer was lost.
          if (!last_tile || here != *last_tile || now_s >= next_tile_request_s) {
            link.requestTiles(++tile_request_id, step.T_map_lidar.translation().head<2>(), tile_radius_m, tiles->held());
            last_tile = here;
            next_tile_request_s = now_s + 10.0;
          }
        }
      }
      if (now_s >= next_status_s) {
        rivermap_msg_BoatStatus status{};
        status.stamp = rivermap::dds::toStamp(step.stamp_s);
        rivermap::dds::toMessage(step.T_map_lidar, localizer.covarianceAt(step.stamp_s), status.pose);
        status.mode = localizer.outdoor() ? rivermap_msg_MODE_OUTDOOR : rivermap_msg_MODE_INDOOR;
        status.uploads_sent = static_cast<std::uint32_t>(sent);
        status.corrections_applied = static_cast<std::uint32_t>(applied);
        status.corrections_refused = static_cast<std::uint32_t>(refused);
        status.last_correction_latency_ms = latencies_ms.empty() ? -1.0 : latencies_ms.back();
        status.last_correction_age_s = -1.0;
        status.tiles_held = tiles ? static_cast<std::uint32_t>(tiles->held().size()) : 0u;
        link.publishStatus(status);
        next_status_s = now_s + 1.0;
      }
      if (!quiet && trajectory.size() % 500 == 1)
        std::fprintf(stderr, "rivermap-client %s: sweep %zu / %zu, %zu uploads, %zu corrections applied\n", boat_id.c_str(),
                     i - begin, end - begin, sent, applied);
    }
    // Corrections still in flight: give the server a moment, they are part of the log.
    const double drain_until = steadySeconds() + (uploads.empty() ? 0.0 : 2.0);
    while (!uploads.empty() && steadySeconds() < drain_until) {
      for (const auto& c : link.takeCorrections()) {
        const auto found = uploads.find(c.request_id);
        if (found == uploads.end()) continue;
        latencies_ms.push_back(1e3 * (steadySeconds() - found->second.sent_s));
        uploads.erase(found);
        ++by_status[statusName(c.status)];
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    log.commit();
    sweep_log.commit();
    rivermap::io::writeTum(out, trajectory);

    std::printf("boat %s: %zu sweeps, %zu uploads (%zu refused by DDS), %.0f bytes per upload\n", boat_id.c_str(),
                trajectory.size(), sent, upload_failures, sent ? static_cast<double>(upload_bytes) / static_cast<double>(sent) : 0.0);
    std::printf("boat %s: corrections", boat_id.c_str());
    for (const auto& [status, count] : by_status) std::printf(" %s %zu", status.c_str(), count);
    std::printf("; applied %zu, refused %zu; unanswered %zu\n", applied, refused, uploads.size());
    std::printf("boat %s: correction latency p50 %.1f ms, p99 %.1f ms, max %.1f ms (upload to answer)\n", boat_id.c_str(),
                quantile(latencies_ms, 0.5), quantile(latencies_ms, 0.99),
                latencies_ms.empty() ? 0.0 : *std::max_element(latencies_ms.begin(), latencies_ms.end()));
    double server_total_ms = 0.0;
    for (double v : server_ms) server_total_ms += v;
    std::printf("boat %s: scan matching %.1f s total, %.2f ms per sweep; relocalization %.2f s total, %.1f ms per "
                "request (server time, %zu requests)\n",
                boat_id.c_str(), 1e-3 * matching_ms, trajectory.empty() ? 0.0 : matching_ms / static_cast<double>(trajectory.size()),
                1e-3 * server_total_ms, server_ms.empty() ? 0.0 : server_total_ms / static_cast<double>(server_ms.size()),
                server_ms.size());
    if (tiles)
      std::printf("boat %s: tiles held %zu, received %zu (%zu bytes in %zu chunks), up-to-date replies %zu\n", boat_id.c_str(),
                  tiles->held().size(), tiles->stats().tiles_received, tiles->stats().bytes_received,
                  tiles->stats().chunks_received, tiles->stats().up_to_date_replies);
    return g_stop.load() ? 130 : 0;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-client: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-client: %s\n", error.what());
    return 1;
  }
}
