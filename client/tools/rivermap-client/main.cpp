// rivermap-client: the onboard client. Reads its sensors (a recorded pass replayed at sensor rate, or, later,
// live sensors), runs the GNSS/SLAM odometry sweep by sweep (client/onboard's runtime), uploads every N-th
// sweep downsampled with its prior to the shore server over DDS, applies the corrections by their scan time,
// keeps sailing when the server is gone, fetches the map tiles around it that it lacks, publishes its pose
// (BoatPose) and status, and writes its TUM trajectory and logs.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "client/link/shore_link.hpp"
#include "client/link/tile_cache.hpp"
#include "client/onboard/dds_pose_output.hpp"
#include "client/onboard/onboard_runtime.hpp"
#include "client/onboard/recorded_pass_source.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct Options {
  std::string pass_dir, out = "client.tum", log_path, profile, boat_id = "boat-1", tile_dir;
  int domain = 0;
  double wait_server_s = 0.0;
  bool quiet = false;
  rivermap::onboard::RecordedPassSettings replay;
  rivermap::onboard::RuntimeConfig runtime;
};

void addOptions(CLI::App& app, Options& o) {
  app.add_option("pass", o.pass_dir, "dataset pass folder (PCD sweeps or captures)")->required();
  app.add_option("--boat-id", o.boat_id, "this boat's id (the key of its DDS samples)")->capture_default_str();
  app.add_option("--dds-profile", o.profile, "Cyclone DDS profile (deploy/dds/*.xml)");
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--every", o.runtime.upload_every, "upload every N-th placed sweep (the paper relocalizes every 10 s)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--rate", o.replay.rate, "replay speed: 1 = sensor rate, 2 = twice as fast, 0 = as fast as possible")
      ->capture_default_str();
  app.add_option("--lidar", o.replay.lidar, "the odometry LiDAR of the pass")->capture_default_str();
  app.add_option("--first", o.replay.first_frame, "first sweep index (the boat powers on there)");
  app.add_option("--frames", o.replay.max_frames, "number of sweeps (0: to the end)");
  app.add_option("--upload-voxel", o.runtime.upload_voxel_m, "voxel of the uploaded scan [m]")->capture_default_str();
  app.add_option("--upload-points", o.runtime.upload_points, "at most this many points per upload")->capture_default_str();
  app.add_option("--tiles", o.tile_dir, "local tile cache folder: fetch the map tiles around the boat into it");
  app.add_option("--tile-radius", o.runtime.tile_radius_m, "radius of the tiles fetched around the boat [m]")->capture_default_str();
  app.add_option("--wait-server", o.wait_server_s, "wait up to this long for the server's status before sailing [s]");
  app.add_option("-o,--out", o.out, "TUM trajectory of the boat (beside it: <out>.sweeps.csv)")->capture_default_str();
  app.add_option("--log", o.log_path, "CSV of the corrections (default: <out>.corrections.csv)");
  app.add_flag("-q,--quiet", o.quiet, "no progress on stderr");
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(values.size() - 1) + 0.5);
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

void waitForServer(rivermap::link::ShoreLink& link, const Options& o) {
  if (o.wait_server_s <= 0.0) return;
  const double until = rivermap::steadySeconds() + o.wait_server_s;
  while (link.secondsSinceServerStatus() < 0.0 && rivermap::steadySeconds() < until && !g_stop.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (link.secondsSinceServerStatus() < 0.0 && !o.quiet)
    std::fprintf(stderr, "rivermap-client %s: no server within %.0f s, sailing on without it\n", o.boat_id.c_str(), o.wait_server_s);
}

void printSummary(const Options& o, const rivermap::onboard::RuntimeStats& s, const rivermap::link::TileCache* tiles) {
  const char* id = o.boat_id.c_str();
  std::printf("boat %s: %zu sweeps, %zu uploads (%zu refused by DDS), %.0f bytes per upload\n", id, s.placed, s.uploads_sent,
              s.upload_failures, s.uploads_sent ? static_cast<double>(s.upload_bytes) / static_cast<double>(s.uploads_sent) : 0.0);
  std::printf("boat %s: corrections", id);
  for (const auto& [status, count] : s.by_status) std::printf(" %s %zu", status.c_str(), count);
  std::printf("; applied %zu, refused %zu; unanswered %zu\n", s.applied, s.refused, s.uploads_sent - std::min(s.uploads_sent, s.answered));
  const auto& l = s.correction_latency_ms;
  std::printf("boat %s: correction latency p50 %.1f ms, p99 %.1f ms, max %.1f ms (upload to answer)\n", id, quantile(l, 0.5),
              quantile(l, 0.99), l.empty() ? 0.0 : *std::max_element(l.begin(), l.end()));
  double server_total_ms = 0.0;
  for (double v : s.server_ms) server_total_ms += v;
  std::printf("boat %s: scan matching %.1f s total, %.2f ms per sweep; relocalization %.2f s total, %.1f ms per request "
              "(server time, %zu requests)\n", id, 1e-3 * s.matching_ms, s.placed ? s.matching_ms / static_cast<double>(s.placed) : 0.0,
              1e-3 * server_total_ms, s.server_ms.empty() ? 0.0 : server_total_ms / static_cast<double>(s.server_ms.size()), s.server_ms.size());
  std::printf("boat %s: sweep to pose p50 %.1f ms, p99 %.1f ms, max %.1f ms\n", id, s.sweep_to_pose_ms.quantile(0.5),
              s.sweep_to_pose_ms.quantile(0.99), s.sweep_to_pose_ms.max_ms());
  if (tiles)
    std::printf("boat %s: tiles held %zu, received %zu (%zu bytes in %zu chunks), up-to-date replies %zu\n", id, tiles->held().size(),
                tiles->stats().tiles_received, tiles->stats().bytes_received, tiles->stats().chunks_received,
                tiles->stats().up_to_date_replies);
}

int run(const Options& o) {
  const auto pass = rivermap::dataset::PassDataset::open(o.pass_dir);
  rivermap::onboard::RuntimeConfig runtime = o.runtime;
  runtime.localizer.pass.lidar = o.replay.lidar;
  rivermap::link::ShoreLinkConfig link_config;
  link_config.boat_id = o.boat_id;
  link_config.domain_id = static_cast<dds_domainid_t>(o.domain);
  if (!o.profile.empty()) link_config.dds_profile_xml = rivermap::dds::loadProfile(o.profile);
  rivermap::link::ShoreLink link(link_config);
  std::unique_ptr<rivermap::link::TileCache> tiles;
  if (!o.tile_dir.empty()) tiles = std::make_unique<rivermap::link::TileCache>(o.tile_dir);
  rivermap::onboard::RunLogs logs(o.out, o.log_path);
  rivermap::onboard::DdsPoseOutput dds_pose(link);
  rivermap::onboard::OnboardRuntime boat(rivermap::pipeline::boatSetupOf(pass, o.replay.lidar), pass.manifest().projection,
                                         runtime, &link, tiles.get(), &logs, {&dds_pose});
  waitForServer(link, o);
  rivermap::onboard::RecordedPassSource source(pass, o.replay);
  rivermap::onboard::SensorEvent event;
  while (!g_stop.load() && !source.finished()) {
    if (source.next(event, 0.05)) boat.handle(event);
    boat.tick(source.health());
    if (!o.quiet && std::holds_alternative<rivermap::onboard::LidarSweep>(event) && boat.stats().sweeps % 500 == 1)
      std::fprintf(stderr, "rivermap-client %s: sweep %zu, %zu uploads, %zu corrections applied\n", o.boat_id.c_str(),
                   boat.stats().sweeps, boat.stats().uploads_sent, boat.stats().applied);
  }
  boat.drain(2.0);  // corrections still in flight are part of the log
  logs.close();
  printSummary(o, boat.stats(), tiles.get());
  return g_stop.load() ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // sweep buffers stay in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "rivermap-client: the onboard client (docs/live-boat.md). On a recorded pass (docs/dataset-format.md) it replays\n"
      "the sweeps and GNSS epochs as the boat received them, at sensor rate (--rate 1) or faster (--rate 0: as fast as\n"
      "the odometry runs); the localization is strictly causal. It runs the GNSS/SLAM odometry, publishes the fused\n"
      "pose (rivermap/boat_pose) and its status, and every --every sweeps uploads the downsampled sweep with its prior\n"
      "pose to rivermap-server over DDS (docs/dds-topics.md). Corrections are applied by their scan time (delay\n"
      "compensation); one that disagrees with the boat's own estimate beyond both covariances is refused. Without a\n"
      "server the boat keeps sailing on its odometry and is corrected again once the server answers. Writes the boat's\n"
      "TUM trajectory (T_map_lidar per sweep), a CSV per sweep and per correction, and prints a summary."};
  Options options;
  options.runtime.localizer.pass.odometry.icp.metric = rivermap::registration::IcpMetric::kPointToPlane;
  addOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  try {
    return run(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-client: %s\n", error.what());
    return 1;
  }
}
