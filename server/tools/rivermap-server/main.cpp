// rivermap-server: the shore server. Loads a map folder, answers the fleet's relocalization requests over
// DDS with a worker pool, serves tiles, publishes the catalog, the fleet status and its own health; stops
// cleanly on SIGTERM or SIGINT.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "server/service/service_region.hpp"
#include "server/service/shore_server.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/systemd/notifier.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

void printMapChanges(const rivermap::map_update::ChangeMonitor& monitor, const std::filesystem::path& file) {
  const auto m = monitor.stats();
  std::fprintf(stderr, "rivermap-server: map changes: %zu scans offered, %zu voted, %zu not used, %zu dropped (queue full); "
               "%.1f ms per scan voted; %zu tiles read, %zu voxels tracked; %zu changes applied (map version %lld); the list: %s\n",
               m.offered, m.used, m.ignored, m.dropped, m.used + m.ignored ? m.observe_ms / static_cast<double>(m.used + m.ignored) : 0.0,
               m.tiles_read, m.tracked_voxels, m.changes_applied, m.map_version, file.string().c_str());
}

/// The --map-changes file's folder must exist (the list and its evidence are written there while serving).
void checkChangesFolder(const std::filesystem::path& changes_file) {
  const auto folder = std::filesystem::absolute(changes_file).parent_path();
  if (!std::filesystem::is_directory(folder))
    throw rivermap::InputError("--map-changes " + changes_file.string() + ": folder " + folder.string() + " does not exist");
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);  // scans and tiles stay in the heap between requests
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  CLI::App app{
      "rivermap-server: the shore server of rivermap. Loads a map folder (docs/map-format.md, built by\n"
      "rivermap-map), answers relocalization requests from every boat over DDS (topics and QoS:\n"
      "docs/dds-topics.md) with a pool of worker threads, serves map tiles to boats that lack them, and\n"
      "publishes the tile catalog, the fleet status and its own health once per second. DDS settings come\n"
      "from a Cyclone DDS profile (deploy/dds/loopback.xml for one machine, deploy/dds/field.xml for the\n"
      "field). Stops cleanly on SIGTERM / SIGINT."};
  rivermap::service::ShoreServerConfig config;
  std::string profile, boats;
  std::size_t budget_mb = 1024;
  bool quiet = false;
  app.add_option("map", config.map_folder, "map folder (map.json, tiles/)")->required();
  app.add_option("--dds-profile", profile, "Cyclone DDS profile (XML; ${VAR:-default} references are expanded)");
  app.add_option("--security", config.security_folder,
                 "DDS Security identity folder (deploy/pki/rivermap-pki enrol ...; docs/security.md); needed by a profile\n"
                 "with <Security> such as deploy/dds/field.xml. Default: $RIVERMAP_SECURITY_DIR")
      ->envname("RIVERMAP_SECURITY_DIR");
  app.add_option("--domain", config.domain_id, "DDS domain id")->capture_default_str();
  app.add_option("--workers", config.workers, "relocalization threads")->capture_default_str();
  app.add_option("--queue", config.queue_capacity, "requests queued before new ones are answered 'busy'")
      ->capture_default_str();
  app.add_option("--max-upload-hz", config.throttle.max_rate_hz,
                 "uploads per second one boat may sustain; more are dropped and counted (the boat is told at most once\n"
                 "a second, as a REJECTED answer)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--upload-burst", config.throttle.burst, "uploads one boat may send at once after a quiet while")
      ->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  app.add_option("--boats", boats, "comma-separated boat ids served (others are rejected); default: any boat");
  app.add_option("--memory-budget-mb", budget_mb, "memory for loaded tiles; least recently used tiles leave")
      ->capture_default_str();
  std::string region;
  app.add_option("--region", region,
                 "X0:Y0:X1:Y1 [m, map frame]: answer only uploads whose prior (and tile requests whose centre) lies in "
                 "[X0, X1) x [Y0, Y1); another server answers the rest (docs/service.md, Regions). Default: the whole map");
  app.add_option("--standby-for", config.standby_for,
                 "stand in for the server of this --server-id: answer nothing while its status arrives, everything (of "
                 "--region) from --standby-timeout after its last one, and stand by again when it is back");
  app.add_option("--standby-timeout", config.standby_timeout_s, "seconds without the active server's status before a standby answers")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 60.0));
  app.add_option("--prefetch-seconds", config.prefetch.lookahead_s,
                 "load the tiles a boat reaches within this many seconds at its speed before it asks (0: off)")
      ->capture_default_str();
  app.add_option("--map-changes", config.map_changes.changes_file,
                 "watch the map for changes: every verified scan votes on what changed since the map was built; the\n"
                 "pending and persistent changes, with the boats and days that saw them, are written to this JSON file\n"
                 "(docs/service.md, Map updates)");
  app.add_option("--map-changes-period", config.map_changes.write_period_s, "seconds between rewrites of the --map-changes file")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_flag("--apply-map-changes", config.apply_map_changes,
               "with --map-changes: write each persistent change into the map folder as its next version (the\n"
               "changed tiles' PCD, .bt and search files; map.json's version + 1 with the change's boats, days and\n"
               "votes under \"updates\"), serve it and announce it in the catalog. The new version is staged beside the map\n"
               "folder: its parent folder must be writable");
  app.add_option("--map-changes-quiet", config.map_changes.apply_after_quiet_s,
                 "--apply-map-changes: apply once no voxel has turned persistent for this many seconds (and at stop), so\n"
                 "that a change goes into one map version")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--server-id", config.server_id, "name in the server status")->capture_default_str();
  app.add_option("--map-id", config.map_id, "name of the map in the tile catalog")->capture_default_str();
  app.add_flag("-q,--quiet", quiet, "no status lines on stderr");
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  try {
    if (!profile.empty()) config.dds_profile_xml = rivermap::dds::loadProfile(profile);
    std::stringstream list(boats);
    for (std::string boat; std::getline(list, boat, ',');)
      if (!boat.empty()) config.boats.insert(boat);
    config.tiles.memory_budget_bytes = budget_mb * 1024 * 1024;
    if (!region.empty()) config.region = rivermap::service::parseServiceRegion(region);
    config.watch_map_changes = !config.map_changes.changes_file.empty();
    if (config.watch_map_changes) checkChangesFolder(config.map_changes.changes_file);
    if (config.apply_map_changes && !config.watch_map_changes)
      throw rivermap::InputError("--apply-map-changes needs --map-changes FILE (the evidence it applies)");
    rivermap::service::ShoreServer server(config);
    const auto manifest = server.manifest();  // one snapshot (a map update may replace the store's meanwhile)
    std::size_t stored = 0;
    for (const auto& tile : manifest->tiles) stored += tile.search.empty() ? 0 : 1;
    if (!quiet)
      std::fprintf(stderr, "rivermap-server: map %s (version %lld, %zu tiles, %zu with stored search structures%s), %zu workers, domain %d%s: serving\n",
                   config.map_folder.string().c_str(), manifest->map_version, manifest->tiles.size(), stored,
                   stored < manifest->tiles.size() ? ": the others are built on first use; `rivermap-map index` stores them" : "",
                   config.workers, static_cast<int>(config.domain_id), config.security_folder.empty() ? "" : ", DDS Security");
    if (!quiet && !config.standby_for.empty())
      std::fprintf(stderr, "rivermap-server: standing by for '%s' (taking over %.1f s after its last status)\n",
                   config.standby_for.c_str(), config.standby_timeout_s);
    if (!quiet && config.region.bounded)
      std::fprintf(stderr, "rivermap-server: region %s (the rest is another server's)\n", rivermap::service::describe(config.region).c_str());
    rivermap::systemd::Notifier systemd;  // under systemd (Type=notify): ready once the map is loaded, then the watchdog
    systemd.ready("serving " + config.map_folder.string());
    server.run(g_stop, [&](double now_s) { systemd.alive(now_s); });
    systemd.stopping();
    const auto c = server.counters();
    if (!quiet)
      std::fprintf(stderr,
                   "rivermap-server: stopped: %llu answered (%llu ok), %llu rejected (%llu busy), %llu tile requests, "
                   "%llu chunks, %llu dropped from another boat's partition, %llu throttled, %llu another region's, "
                   "%llu left to the active server, %llu takeovers\n",
                   static_cast<unsigned long long>(c.answered), static_cast<unsigned long long>(c.ok),
                   static_cast<unsigned long long>(c.rejected), static_cast<unsigned long long>(c.busy),
                   static_cast<unsigned long long>(c.tile_requests), static_cast<unsigned long long>(c.chunks_sent),
                   static_cast<unsigned long long>(c.wrong_partition), static_cast<unsigned long long>(c.throttled),
                   static_cast<unsigned long long>(c.other_region), static_cast<unsigned long long>(c.standing_by),
                   static_cast<unsigned long long>(c.takeovers));
    const auto t = server.tileStats();
    if (!quiet)
      std::fprintf(stderr, "rivermap-server: tiles: %zu loads (%zu stored search structures read, %zu built), %.0f ms loading in all; "
                   "%zu prefetch tracks\n", t.loads, t.search_read, t.search_built, t.load_ms_total,
                   server.prefetchStats().tracks);
    if (!quiet && server.mapChanges()) printMapChanges(*server.mapChanges(), config.map_changes.changes_file);
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-server: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-server: %s\n", error.what());
    return 1;
  }
  return 0;
}
