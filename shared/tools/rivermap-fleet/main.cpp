// rivermap-fleet: the whole loop on one machine. Starts rivermap-server on a map and one boat per --boat on
// loopback DDS (a discovery tag of its own): a recorded-pass client, or (--live) the live client fed by
// rivermap-replay and a real gpsd; optionally kills and restarts the server mid-run; then scores every boat's
// trajectory against its pass's ground truth per section kind and prints one table with the correction latencies.
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include "shared/core/child_process.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"
#include "shared/tools/rivermap-fleet/fleet_boat.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/tools/rivermap-fleet/fleet_report.hpp"
#include "shared/tools/rivermap-fleet/topic_recorder.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rivermap::fleet::FleetBoat;

struct Options {
  std::string map, out = "fleet", profile, map_changes;
  std::vector<std::string> boats;
  double restart_after_s = 0.0, server_down_s = 3.0;
  int console_port = -1;  ///< negative: no console
  std::size_t workers = 2;
  bool live = false, secure = false;
  bool keep_map_changes = false, apply_map_changes = false;
  rivermap::fleet::FleetSettings fleet;
};

void addOptions(CLI::App& app, Options& o) {
  app.add_option("--map", o.map, "map folder the server loads (without it: no server, the boats sail on GNSS and odometry)");
  app.add_option("--boat", o.boats, "NAME=PASS_FOLDER[@FIRST_SWEEP], one per boat")->required();
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  app.add_option("--dds-profile", o.profile, "Cyclone DDS profile (default: deploy/dds/loopback.xml of the source tree)");
  app.add_flag("--live", o.live,
               "sail every boat through the live path: its configuration written from the pass, the live client, the pass's\n"
               "captures played as UDP packets and its NMEA through a pty and a real gpsd (rivermap-replay), at sensor rate.\n"
               "Needs passes with their LiDARs as captures (rivermap-sim --lidar-format capture)");
  app.add_option("--lidar-late", o.fleet.lidar_late_s,
                 "--live: the LiDARs start this long after the GNSS stream, as on a boat powering on [s]")->capture_default_str();
  app.add_option("--port-offset", o.fleet.port_offset,
                 "--live: boat i's LiDAR ports are the pass's + this + 20 i; its gpsd listens on 22947 + this + 20 i")
      ->capture_default_str();
  app.add_option("--replay-arg", o.fleet.replay_args,
                 "--live: one more rivermap-replay argument for every boat, repeated per word (faults: --replay-arg=--drop\n"
                 "--replay-arg=0.05)")->allow_extra_args(false);
  app.add_option("--rate", o.fleet.rate, "recorded boats' replay speed: 1 = sensor rate, 0 = as fast as they can")->capture_default_str();
  app.add_option("--every", o.fleet.every, "each boat uploads every N-th sweep")->capture_default_str();
  app.add_option("--frames", o.fleet.frames, "sweeps per boat (0: the whole pass)");
  app.add_option("--workers", o.workers, "server worker threads")->capture_default_str();
  app.add_option("--map-changes", o.map_changes,
                 "the server watches the map for changes and writes their list to this JSON file, every second, and its\n"
                 "evidence beside it (FILE.evidence); both are removed first (rivermap-server --map-changes; docs/service.md,\n"
                 "Map updates)");
  app.add_flag("--keep-map-changes", o.keep_map_changes,
               "--map-changes: keep the FILE and its evidence of an earlier run, so that this run's scans add to them (a\n"
               "fleet run is one day of the river; docs/service.md)");
  app.add_flag("--apply-map-changes", o.apply_map_changes,
               "--map-changes: the server writes the persistent changes into --map as its next version (rivermap-server\n"
               "--apply-map-changes): the map folder is changed");
  app.add_option("--restart-server-after", o.restart_after_s, "kill the server (SIGKILL) after this many seconds and start it again");
  app.add_option("--server-down", o.server_down_s, "how long the killed server stays down [s]")->capture_default_str();
  app.add_flag("--secure", o.secure,
               "run every participant with DDS Security: a PKI is made in <out>/pki (rivermap-pki) with the server\n"
               "'shore', the console 'console' and every boat enrolled under its name; docs/security.md");
  app.add_option("--console", o.console_port,
                 "also start rivermap-console on this port of 127.0.0.1 (0: any free one) and print its URL; its log is\n"
                 "<out>/console.log");
}

constexpr const char* kServerIdentity = "shore";
constexpr const char* kConsoleIdentity = "console";

// A fresh PKI in <out>/pki with the server, the console and every boat enrolled (rivermap-pki beside this
// program); its identities are what each child is started with.
fs::path makeFleetPki(const rivermap::fleet::FleetSettings& fleet, const std::vector<std::string>& boat_names) {
  const fs::path pki = fleet.out / "pki";
  const fs::path tool = fleet.bin / "rivermap-pki";
  const fs::path log = fleet.out / "pki.log";
  fs::remove_all(pki);
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {tool.string()});
    rivermap::ChildProcess step(args, {}, log.string());
    if (step.wait(std::chrono::seconds(60)) != 0)
      throw rivermap::InputError("rivermap-pki " + args[1] + " failed (see " + log.string() + ")");
  };
  run({"init", pki.string()});
  run({"enrol", pki.string(), "server", kServerIdentity});
  run({"enrol", pki.string(), "console", kConsoleIdentity});
  for (const auto& name : boat_names) run({"enrol", pki.string(), "boat", name});
  return pki;
}

// Starts rivermap-console beside the fleet and waits (10 s at most) for the URL it prints once it listens.
std::unique_ptr<rivermap::ChildProcess> startConsole(const Options& o, const rivermap::fleet::FleetSettings& fleet) {
  if (o.console_port < 0) return nullptr;
  const fs::path log = fleet.out / "console.log";
  fs::remove(log);
  std::vector<std::string> argv{(fleet.bin / "rivermap-console").string(), "--dds-profile", fleet.dds_profile.string(),
                                "--port", std::to_string(o.console_port)};
  if (!o.map.empty()) argv.insert(argv.end(), {"--map", o.map});
  const auto security = fleet.securityArgs(kConsoleIdentity);
  argv.insert(argv.end(), security.begin(), security.end());
  auto console = std::make_unique<rivermap::ChildProcess>(argv, fleet.env, log.string());
  for (const double until_s = rivermap::steadySeconds() + 10.0; rivermap::steadySeconds() < until_s;) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
      const std::size_t at = line.find("http://");
      if (line.find("listening on") != std::string::npos && at != std::string::npos) {
        std::fprintf(stderr, "rivermap-fleet: console at %s\n", line.substr(at).c_str());
        return console;
      }
    }
    if (!console->running()) break;
    std::this_thread::sleep_for(100ms);
  }
  throw rivermap::InputError("rivermap-console did not start (see " + log.string() + ")");
}

// Starts the live clients, waits until each says it is sailing, then starts every boat's streams.
void startLive(std::vector<std::unique_ptr<FleetBoat>>& boats) {
  for (auto& boat : boats) boat->startLiveClient();
  const double until_s = rivermap::steadySeconds() + 60.0;
  for (auto& boat : boats) {
    while (!boat->clientReady()) {
      if (rivermap::steadySeconds() > until_s || !boat->poll(rivermap::steadySeconds(), 0.0))
        throw rivermap::InputError(boat->spec().name + ": the live client never said it was sailing (see " + boat->log().string() + ")");
      std::this_thread::sleep_for(50ms);
    }
  }
  for (auto& boat : boats) boat->startStreams();
}

// The settings every child shares: programs beside this one, the DDS profile, the output folder and a
// discovery tag of the fleet's own (inherited when set, so that a test can choose it).
std::string prepareFleet(Options& o) {
  auto& fleet = o.fleet;
  fleet.bin = fs::canonical("/proc/self/exe").parent_path();
  fleet.dds_profile = o.profile.empty() ? fleet.bin.parent_path().parent_path() / "deploy/dds/loopback.xml" : fs::path(o.profile);
  if (!fs::exists(fleet.dds_profile)) fleet.dds_profile = RIVERMAP_SOURCE_DIR "/deploy/dds/loopback.xml";
  fleet.server = !o.map.empty();
  if (fleet.server && !fs::exists(fs::path(o.map) / "map.json"))
    throw rivermap::InputError(o.map + ": no map.json (build one with rivermap-map build)");
  fleet.out = o.out;
  fs::create_directories(fleet.out);
  const char* inherited_tag = std::getenv("RIVERMAP_DDS_TAG");
  const std::string tag = inherited_tag ? inherited_tag : "rivermap-fleet-" + std::to_string(::getpid());
  fleet.env = {{"RIVERMAP_DDS_TAG", tag}};
  ::setenv("RIVERMAP_DDS_TAG", tag.c_str(), 1);  // the fleet's own participant discovers only its boats
  return tag;
}

// Starts (and, after a kill, starts again) rivermap-server for the fleet's boats.
class FleetServer {
 public:
  FleetServer(const Options& o, std::string boat_names) : o_(o), boat_names_(std::move(boat_names)) {
    fs::remove(o.fleet.out / "server.log");
    if (!o.map_changes.empty() && !o.keep_map_changes) {  // from nothing (a restart within the run resumes)
      fs::remove(o.map_changes);
      fs::remove(o.map_changes + ".evidence");
    }
    start();
  }
  void start() {
    const auto& fleet = o_.fleet;
    if (!fleet.server) return;
    std::vector<std::string> argv{(fleet.bin / "rivermap-server").string(), o_.map, "--dds-profile", fleet.dds_profile.string(),
                                  "--workers", std::to_string(o_.workers), "--boats", boat_names_};
    const auto security = fleet.securityArgs(kServerIdentity);
    argv.insert(argv.end(), security.begin(), security.end());
    if (!o_.map_changes.empty()) argv.insert(argv.end(), {"--map-changes", o_.map_changes, "--map-changes-period", "1"});
    if (o_.apply_map_changes) argv.push_back("--apply-map-changes");
    process_ = std::make_unique<rivermap::ChildProcess>(argv, fleet.env, (fleet.out / "server.log").string());
  }
  /// SIGKILL, `down_s` of silence, and a new server.
  void restart(double down_s) {
    process_->signal(SIGKILL);
    process_->wait(5s);
    std::this_thread::sleep_for(std::chrono::duration<double>(down_s));
    start();
  }
  bool running() const { return process_ != nullptr; }
  /// SIGTERM; false when it did not stop cleanly.
  bool stop() {
    if (!process_) return true;
    process_->signal(SIGTERM);
    return process_->wait(15s) == 0;
  }

 private:
  const Options& o_;
  std::string boat_names_;
  std::unique_ptr<rivermap::ChildProcess> process_;
};

// Polls the boats until every client has ended; kills and restarts the server once if asked to.
void sailUntilDone(std::vector<std::unique_ptr<FleetBoat>>& boats, FleetServer& server, const Options& o) {
  const double started_s = rivermap::steadySeconds();
  bool restarted = o.restart_after_s <= 0.0;
  for (;;) {
    bool any = false;
    for (auto& boat : boats) any = boat->poll(rivermap::steadySeconds(), 2.0) || any;
    if (!any) return;
    const double elapsed_s = rivermap::steadySeconds() - started_s;
    if (server.running() && !restarted && elapsed_s >= o.restart_after_s) {
      std::fprintf(stderr, "rivermap-fleet: killing the server at %.1f s; back in %.1f s\n", elapsed_s, o.server_down_s);
      server.restart(o.server_down_s);
      restarted = true;
    }
    std::this_thread::sleep_for(100ms);
  }
}

// The table: one row per boat, scored against its pass's ground truth; the number of boats that failed.
int reportBoats(std::vector<std::unique_ptr<FleetBoat>>& boats, const rivermap::fleet::FleetSettings& fleet) {
  int failures = 0;
  rivermap::fleet::printHeader(stdout);
  for (auto& boat : boats) {
    const int rc = boat->finish();
    const auto& name = boat->spec().name;
    if (rc != 0 || !fs::exists(boat->trajectory())) {
      std::printf("%-8s failed with exit code %d (see %s)\n", name.c_str(), rc, boat->log().c_str());
      ++failures;
    } else if (!rivermap::fleet::printBoatRow(stdout, name, boat->spec().pass, boat->trajectory(), fleet.out / (name + ".eval.json"))) {
      ++failures;
    }
  }
  rivermap::fleet::printFooter(stdout);
  return failures;
}

int run(Options& o) {
  const std::string tag = prepareFleet(o);
  auto& fleet = o.fleet;
  std::vector<rivermap::fleet::BoatSpec> specs;
  std::vector<std::string> boat_names;
  for (const auto& text : o.boats) {
    specs.push_back(rivermap::fleet::parseBoat(text));
    boat_names.push_back(specs.back().name);
  }
  if (o.secure) fleet.pki = makeFleetPki(fleet, boat_names);
  const fs::path recorder_identity = fleet.pki.empty() ? fs::path() : fleet.pki / "identities" / kConsoleIdentity;
  rivermap::fleet::TopicRecorder topics(rivermap::dds::loadProfile(fleet.dds_profile.string()), fleet.out, recorder_identity);
  std::vector<std::unique_ptr<FleetBoat>> boats;
  std::string names;
  for (auto& spec : specs) {
    boats.push_back(std::make_unique<FleetBoat>(std::move(spec), fleet, boats.size()));
    names += (names.empty() ? "" : ",") + boats.back()->spec().name;
  }
  FleetServer server(o, names);
  auto console = startConsole(o, fleet);
  std::fprintf(stderr, "rivermap-fleet: %s, %zu boats%s, DDS tag %s%s\n", fleet.server ? ("server on " + o.map).c_str() : "no server",
               boats.size(), o.live ? " through the live path" : "", tag.c_str(), o.secure ? ", DDS Security" : "");
  if (o.live)
    startLive(boats);
  else
    for (auto& boat : boats) boat->startRecorded();
  sailUntilDone(boats, server, o);
  topics.stop();
  int failures = 0;
  if (console) {
    console->signal(SIGTERM);
    if (console->wait(10s) != 0) {
      std::fprintf(stderr, "rivermap-fleet: the console did not stop cleanly (see %s/console.log)\n", o.out.c_str());
      ++failures;
    }
  }
  if (!server.stop()) {
    std::fprintf(stderr, "rivermap-fleet: the server did not stop cleanly (see %s/server.log)\n", o.out.c_str());
    ++failures;
  }
  failures += reportBoats(boats, fleet);
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rivermap-fleet: the shore server and N simulated boats on one machine, over loopback DDS, in one\n"
      "command. Starts rivermap-server on --map and one boat per --boat (each on its own pass, or a different\n"
      "part of one): a rivermap-client replaying the pass folder, or with --live the live client fed by\n"
      "rivermap-replay (UDP packets) and a real gpsd (NMEA through a pty), as on a boat. Waits for the boats to\n"
      "finish, stops the server, and prints per boat the horizontal ATE in each section kind (against the pass's\n"
      "ground truth) and the correction latency. Outputs go to --out: <boat>.tum (+ .sweeps.csv, .corrections.csv,\n"
      "live: .status.csv), <boat>.eval.json, <boat>.log, server.log; live also <boat>.yaml, .replay.log, .gpsd.log.\n"
      "The fleet also records what the boats publish, as a console would: <boat>.topic_status.csv (rivermap/boat_status)\n"
      "and <boat>.topic_pose.csv (rivermap/boat_pose). --console also starts the shore console (rivermap-console).\n"
      "Example: rivermap-fleet --map out/demo/map --boat boat-1=out/demo/navigation --boat boat-2=out/demo/survey"};
  Options options;
  addOptions(app, options);
  CLI11_PARSE(app, argc, argv);
  if ((options.keep_map_changes || options.apply_map_changes) && options.map_changes.empty()) {
    std::fprintf(stderr, "rivermap-fleet: --keep-map-changes and --apply-map-changes need --map-changes FILE\n");
    return 2;
  }
  try {
    return run(options);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-fleet: %s\n", error.what());
    return 1;
  }
}
