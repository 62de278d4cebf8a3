// rivermap-client: the onboard client. Reads its sensors (live, from a boat's configuration file, or a recorded
// pass replayed at sensor rate), runs the GNSS/SLAM odometry sweep by sweep (client/onboard's runtime), uploads
// every N-th sweep downsampled with its prior to the shore server over DDS, applies the corrections by their
// scan time, keeps sailing when the server is gone, fetches the map tiles around it that it lacks, publishes its
// pose (BoatPose, NMEA) and status, records what it receives, and writes its TUM trajectory and logs.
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
#include "client/onboard/boat_config.hpp"
#include "client/onboard/dds_pose_output.hpp"
#include "client/onboard/live_sensor_source.hpp"
#include "client/onboard/nmea_pose_output.hpp"
#include "client/onboard/onboard_runtime.hpp"
#include "client/onboard/recorded_pass_source.hpp"
#include "client/onboard/service_recording.hpp"
#include "shared/systemd/notifier.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

struct Options {
  std::string pass_dir, config, out, log_path, profile, boat_id = "boat-1", tile_dir, nmea_udp, write_config, security;
  int domain = 0, port_offset = 0;
  std::string gpsd_port = "2947";
  double wait_server_s = 0.0, duration_s = 0.0;
  bool quiet = false;
  rivermap::onboard::RecordedPassSettings replay;
  rivermap::onboard::RuntimeConfig runtime;
};

void addOptions(CLI::App& app, Options& o) {
  auto* pass = app.add_option("pass", o.pass_dir, "replay this dataset pass folder (PCD sweeps or captures)");
  auto* config = app.add_option("--config", o.config, "live: the boat's configuration (YAML, docs/live-boat.md); the\n"
                                                      "sensors are read as they stream")->check(CLI::ExistingFile);
  pass->excludes(config);
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: at the pass's end, or never live)");
  app.add_option("--nmea-udp", o.nmea_udp, "also send the fused pose as NMEA (GGA, RMC, HDT) to IPV4:PORT");
  app.add_option("--write-config", o.write_config,
                 "with a pass: write the configuration of the boat that made it (mountings, map frame, water level,\n"
                 "its LiDARs on their capture ports + --port-offset, GNSS from gpsd on --gpsd-port) and exit; a live\n"
                 "client with it runs as that boat when rivermap-replay plays the pass")->needs(pass);
  app.add_option("--port-offset", o.port_offset, "--write-config: added to the LiDARs' ports")->capture_default_str();
  app.add_option("--gpsd-port", o.gpsd_port, "--write-config: gpsd's port on 127.0.0.1")->capture_default_str();
  app.add_option("--boat-id", o.boat_id, "this boat's id (the key of its DDS samples)")->capture_default_str();
  app.add_option("--dds-profile", o.profile, "Cyclone DDS profile (deploy/dds/*.xml)");
  app.add_option("--domain", o.domain, "DDS domain id")->capture_default_str();
  app.add_option("--security", o.security,
                 "DDS Security identity folder (deploy/pki/rivermap-pki enrol ...; docs/security.md); needed by a profile\n"
                 "with <Security> such as deploy/dds/field.xml. Default: $RIVERMAP_SECURITY_DIR")
      ->envname("RIVERMAP_SECURITY_DIR");
  app.add_option("--every", o.runtime.upload_every, "upload every N-th placed sweep (the paper relocalizes every 10 s)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--rate", o.replay.rate, "replay speed: 1 = sensor rate, 2 = twice as fast, 0 = as fast as possible")
      ->capture_default_str();
  app.add_option("--lidar", o.replay.lidar, "the odometry LiDAR of the pass")->capture_default_str();
  auto* first = app.add_option("--first", o.replay.first_frame, "first sweep index (the boat powers on there)");
  auto* frames = app.add_option("--frames", o.replay.max_frames, "number of sweeps (0: to the end)");
  app.add_option("--event-order", o.replay.event_order,
                 "replay the sweeps and epochs a live run handled, in its order (its <out>.events.csv): reproduces that\n"
                 "run offline, late epochs and dropped sweeps included")
      ->check(CLI::ExistingFile)->excludes(first)->excludes(frames);
  app.add_option("--upload-voxel", o.runtime.upload_voxel_m, "voxel of the uploaded scan [m]")->capture_default_str();
  app.add_option("--upload-points", o.runtime.upload_points, "at most this many points per upload")->capture_default_str();
  app.add_option("--tiles", o.tile_dir, "local tile cache folder: fetch the map tiles around the boat into it");
  app.add_option("--tile-radius", o.runtime.tile_radius_m, "radius of the tiles fetched around the boat [m]")->capture_default_str();
  app.add_option("--wait-server", o.wait_server_s, "wait up to this long for the server's status before sailing [s]");
  app.add_option("-o,--out", o.out, "TUM trajectory of the boat (beside it: <out>.sweeps.csv); replay default client.tum,\n"
                                    "live default the configuration's recording.trajectory_log");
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

void printSensors(const Options& o, const rivermap::onboard::SensorHealth& h) {
  for (const auto& l : h.lidars)
    std::printf("boat %s: %s %zu sweeps (%zu dropped), %zu packets (%zu lost, %zu out of order), clock %s, %zu jumps\n",
                o.boat_id.c_str(), l.lidar.c_str(), l.sweeps, l.sweeps_dropped, l.packets, l.packets_lost, l.packets_reordered,
                l.pps_locked ? "PPS-locked" : "host", l.clock_jumps);
  std::printf("boat %s: GNSS %zu epochs from %s\n", o.boat_id.c_str(), h.gnss.epochs, h.gnss.source.c_str());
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

// The loop both sources share: events into the runtime, the runtime's tick, systemd told it is alive.
void sail(rivermap::onboard::SensorSource& source, rivermap::onboard::OnboardRuntime& boat, const Options& o) {
  rivermap::systemd::Notifier systemd;
  systemd.ready("sailing");
  const double until_s = o.duration_s > 0.0 ? rivermap::steadySeconds() + o.duration_s : 1e300;
  rivermap::onboard::SensorEvent event;
  std::size_t reported = 0;
  auto logged_mode = boat.mode();
  std::uint32_t logged_faults = 0;
  while (!g_stop.load() && !source.finished() && rivermap::steadySeconds() < until_s) {
    if (source.next(event, 0.05)) boat.handle(event);
    boat.tick(source.health());
    systemd.alive(rivermap::steadySeconds());
    // Every change of mode or faults: a journal line, and the status line `systemctl status` shows.
    if (boat.mode() != logged_mode || boat.faults() != logged_faults) {
      logged_mode = boat.mode(), logged_faults = boat.faults();
      const std::string state = std::string(rivermap::onboard::toString(logged_mode)) + ", faults " +
                                rivermap::onboard::faultNames(logged_faults);
      std::fprintf(stderr, "rivermap-client %s: %s (sweep %zu)\n", o.boat_id.c_str(), state.c_str(), boat.stats().sweeps);
      systemd.status(state);
    }
    if (!o.quiet && boat.stats().sweeps >= reported + 500) {
      reported = boat.stats().sweeps;
      std::fprintf(stderr, "rivermap-client %s: sweep %zu, %s, %zu uploads, %zu corrections applied\n", o.boat_id.c_str(),
                   boat.stats().sweeps, rivermap::onboard::toString(boat.mode()), boat.stats().uploads_sent, boat.stats().applied);
    }
  }
  systemd.stopping();
  boat.drain(2.0);  // corrections still in flight are part of the log
}

rivermap::link::ShoreLinkConfig linkConfig(const std::string& boat_id, int domain, const std::string& profile,
                                           const std::string& security) {
  rivermap::link::ShoreLinkConfig link;
  link.boat_id = boat_id;
  link.domain_id = static_cast<dds_domainid_t>(domain);
  if (!profile.empty()) link.dds_profile_xml = rivermap::dds::loadProfile(profile);
  link.security_folder = security;
  return link;
}

std::vector<rivermap::onboard::PoseOutput*> outputs(rivermap::onboard::DdsPoseOutput& dds,
                                                    std::unique_ptr<rivermap::onboard::NmeaPoseOutput>& nmea) {
  std::vector<rivermap::onboard::PoseOutput*> all{&dds};
  if (nmea) all.push_back(nmea.get());
  return all;
}

int writeConfig(const Options& o) {
  const auto pass = rivermap::dataset::PassDataset::open(o.pass_dir);
  rivermap::onboard::BoatConfig config = rivermap::onboard::boatConfigOf(pass, o.replay.lidar, o.port_offset);
  config.boat_id = o.boat_id;
  config.gnss.gpsd.port = o.gpsd_port;
  config.dds_domain = o.domain;
  config.upload_every = o.runtime.upload_every;
  if (!o.profile.empty()) config.dds_profile = o.profile;
  if (!o.tile_dir.empty()) config.tile_cache = o.tile_dir;
  rivermap::onboard::writeBoatConfig(o.write_config, config);
  std::printf("wrote %s: boat %s, %zu LiDARs (odometry %s on port %d), GNSS from gpsd 127.0.0.1:%s\n", o.write_config.c_str(),
              config.boat_id.c_str(), config.lidars.size(), config.odometryLidar().name.c_str(), config.odometryLidar().data_port,
              o.gpsd_port.c_str());
  return 0;
}

rivermap::onboard::NmeaOutputSettings nmeaSettingsOf(const std::string& udp) {
  rivermap::onboard::NmeaOutputSettings settings;
  settings.udp = udp;
  return settings;
}

int runRecorded(const Options& o) {
  const auto pass = rivermap::dataset::PassDataset::open(o.pass_dir);
  rivermap::onboard::RuntimeConfig runtime = o.runtime;
  runtime.localizer.pass.lidar = o.replay.lidar;
  rivermap::link::ShoreLink link(linkConfig(o.boat_id, o.domain, o.profile, o.security));
  std::unique_ptr<rivermap::link::TileCache> tiles;
  if (!o.tile_dir.empty()) tiles = std::make_unique<rivermap::link::TileCache>(o.tile_dir);
  rivermap::onboard::RunLogs logs(o.out.empty() ? "client.tum" : o.out, o.log_path);
  rivermap::onboard::DdsPoseOutput dds_pose(link);
  std::unique_ptr<rivermap::onboard::NmeaPoseOutput> nmea;
  if (!o.nmea_udp.empty()) nmea = std::make_unique<rivermap::onboard::NmeaPoseOutput>(nmeaSettingsOf(o.nmea_udp), pass.manifest().projection);
  rivermap::onboard::OnboardRuntime boat(rivermap::pipeline::boatSetupOf(pass, o.replay.lidar), pass.manifest().projection,
                                         runtime, &link, tiles.get(), &logs, outputs(dds_pose, nmea));
  waitForServer(link, o);
  rivermap::onboard::RecordedPassSource source(pass, o.replay);
  sail(source, boat, o);
  logs.close();
  if (source.unmatchedEvents())
    std::fprintf(stderr, "rivermap-client: %s: %zu events not in the pass (skipped)\n", o.replay.event_order.c_str(),
                 source.unmatchedEvents());
  printSummary(o, boat.stats(), tiles.get());
  return g_stop.load() ? 130 : 0;
}

int runLive(Options o) {
  const rivermap::onboard::BoatConfig config = rivermap::onboard::readBoatConfig(o.config);
  o.boat_id = config.boat_id;
  rivermap::onboard::RuntimeConfig runtime = o.runtime;
  runtime.localizer.pass.lidar = config.odometryLidar().name;
  runtime.upload_every = config.upload_every;
  runtime.tile_radius_m = config.tile_radius_m;
  rivermap::link::ShoreLink link(linkConfig(config.boat_id, config.dds_domain, config.dds_profile.string(), o.security));
  std::unique_ptr<rivermap::link::TileCache> tiles;
  if (!config.tile_cache.empty()) tiles = std::make_unique<rivermap::link::TileCache>(config.tile_cache);
  const std::string out = !o.out.empty() ? o.out : config.trajectory_log.string();
  std::unique_ptr<rivermap::onboard::RunLogs> logs;
  if (!out.empty()) logs = std::make_unique<rivermap::onboard::RunLogs>(out, o.log_path);
  rivermap::onboard::DdsPoseOutput dds_pose(link);
  rivermap::onboard::NmeaOutputSettings nmea_settings = config.nmea_output;
  if (!o.nmea_udp.empty()) nmea_settings.udp = o.nmea_udp;
  std::unique_ptr<rivermap::onboard::NmeaPoseOutput> nmea;
  if (!nmea_settings.udp.empty() || !nmea_settings.serial.empty())
    nmea = std::make_unique<rivermap::onboard::NmeaPoseOutput>(nmea_settings, config.projection);
  rivermap::onboard::OnboardRuntime boat(rivermap::onboard::boatSetupOf(config), config.projection, runtime, &link, tiles.get(),
                                         logs.get(), outputs(dds_pose, nmea));
  rivermap::onboard::LiveSettings live = rivermap::onboard::liveSettingsOf(config);
  std::unique_ptr<rivermap::onboard::ServiceRecording> recording;
  if (!config.recording_folder.empty()) {
    rivermap::recording::RecorderSettings settings;
    settings.folder = config.recording_folder;
    settings.budget_bytes = static_cast<std::uint64_t>(config.recording_budget_gb * (1ull << 30));
    settings.rotate_after_s = config.recording_rotate_s;
    recording = std::make_unique<rivermap::onboard::ServiceRecording>(settings);
    live.packet_tap = recording->packetTap();
    live.epoch_tap = recording->epochTap();
  }
  rivermap::onboard::LiveSensorSource source(live, [&](const std::string& message) {
    std::fprintf(stderr, "rivermap-client %s: %s\n", config.boat_id.c_str(), message.c_str());
  });
  waitForServer(link, o);
  sail(source, boat, o);
  if (recording) recording->close();
  if (logs) logs->close();
  printSensors(o, source.health());
  printSummary(o, boat.stats(), tiles.get());
  return 0;  // stopped by SIGTERM / SIGINT or --duration: a service's normal end
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // sweep buffers stay in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{
      "rivermap-client: the onboard client (docs/live-boat.md). Live (--config BOAT.yaml) it reads the boat's Velodynes\n"
      "over UDP and its GNSS from gpsd or a serial port as they stream; on a recorded pass (docs/dataset-format.md) it\n"
      "replays the sweeps and GNSS epochs as the boat received them, at sensor rate (--rate 1) or faster (--rate 0: as\n"
      "fast as the odometry runs). The same runtime either way, strictly causal. It runs the GNSS/SLAM odometry, publishes the fused\n"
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
  if (options.pass_dir.empty() && options.config.empty()) {
    std::fprintf(stderr, "rivermap-client: give a pass folder to replay, or --config BOAT.yaml for live sensors (see --help)\n");
    return 2;
  }
  try {
    if (!options.write_config.empty()) return writeConfig(options);
    return options.config.empty() ? runRecorded(options) : runLive(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-client: %s\n", error.what());
    return 1;
  }
}
