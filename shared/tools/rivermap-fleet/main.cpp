// rivermap-fleet: the whole loop on one machine. Starts rivermap-server on a map and one rivermap-client per
// boat on loopback DDS (a discovery tag of its own), optionally kills and restarts the server mid-run, then
// scores every boat's trajectory against its pass's ground truth per section kind and prints one table
// with the correction latencies.
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "shared/core/child_process.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/eval/report_json.hpp"
#include "shared/io/tum_trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

struct Boat {
  std::string name;
  fs::path pass;
  std::size_t first = 0;
  std::unique_ptr<rivermap::ChildProcess> process;
};

// NAME=PASS or NAME=PASS@FIRST_SWEEP
Boat parseBoat(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw rivermap::InputError("--boat " + text + ": expected NAME=PASS_FOLDER[@FIRST_SWEEP]");
  Boat boat;
  boat.name = text.substr(0, eq);
  std::string rest = text.substr(eq + 1);
  const auto at = rest.rfind('@');
  if (at != std::string::npos) {
    try {
      boat.first = std::stoul(rest.substr(at + 1));
    } catch (const std::exception&) {
      throw rivermap::InputError("--boat " + text + ": FIRST_SWEEP after '@' is not a number");
    }
    rest = rest.substr(0, at);
  }
  boat.pass = rest;
  return boat;
}

struct CorrectionSummary {
  std::size_t answered = 0, ok = 0, applied = 0;
  std::vector<double> latency_ms;
};

// The client's corrections CSV: request_id,scan_stamp_s,latency_ms,server_ms,status,verdict,...
CorrectionSummary readCorrections(const fs::path& csv) {
  CorrectionSummary s;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string request, stamp, latency, server, status, verdict;
    std::getline(fields, request, ',');
    std::getline(fields, stamp, ',');
    std::getline(fields, latency, ',');
    std::getline(fields, server, ',');
    std::getline(fields, status, ',');
    std::getline(fields, verdict, ',');
    ++s.answered;
    if (status == "ok") ++s.ok;
    if (verdict == "applied") ++s.applied;
    if (!latency.empty() && latency[0] != '-') s.latency_ms.push_back(std::stod(latency));
  }
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

double rmseOf(const rivermap::eval::EvaluationReport& report, rivermap::eval::SectionGroup group, bool vertical = false) {
  for (const auto& s : report.sections)
    if (s.group == group) return vertical ? s.ate.vertical_m.rmse : s.ate.horizontal_m.rmse;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "rivermap-fleet: the shore server and N simulated boats on one machine, over loopback DDS, in one\n"
      "command. Starts rivermap-server on --map and one rivermap-client per --boat (each on its own pass,\n"
      "or a different part of one), waits for the boats to finish, stops the server, and prints per boat the\n"
      "horizontal ATE in each section kind (against the pass's ground truth) and the correction latency.\n"
      "Outputs go to --out: <boat>.tum, <boat>.tum.corrections.csv, <boat>.eval.json, <boat>.log, server.log.\n"
      "Example: rivermap-fleet --map out/demo/map --boat boat-1=out/demo/navigation --boat boat-2=out/demo/survey"};
  std::string map, out = "fleet", profile, server_extra;
  std::vector<std::string> boat_args;
  double rate = 0.0, restart_after_s = 0.0, server_down_s = 3.0;
  std::size_t every = 100, workers = 2, frames = 0;
  app.add_option("--map", map, "map folder the server loads")->required();
  app.add_option("--boat", boat_args, "NAME=PASS_FOLDER[@FIRST_SWEEP], one per boat")->required();
  app.add_option("--out", out, "output folder")->capture_default_str();
  app.add_option("--dds-profile", profile, "Cyclone DDS profile (default: deploy/dds/loopback.xml of the source tree)");
  app.add_option("--rate", rate, "replay speed of the boats: 1 = sensor rate, 0 = as fast as they can")->capture_default_str();
  app.add_option("--every", every, "each boat uploads every N-th sweep")->capture_default_str();
  app.add_option("--frames", frames, "sweeps per boat (0: the whole pass)");
  app.add_option("--workers", workers, "server worker threads")->capture_default_str();
  app.add_option("--restart-server-after", restart_after_s, "kill the server (SIGKILL) after this many seconds and start it again");
  app.add_option("--server-down", server_down_s, "how long the killed server stays down [s]")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
    if (profile.empty()) profile = (bin.parent_path().parent_path() / "deploy/dds/loopback.xml").string();
    if (!fs::exists(profile)) profile = RIVERMAP_SOURCE_DIR "/deploy/dds/loopback.xml";
    if (!fs::exists(fs::path(map) / "map.json")) throw rivermap::InputError(map + ": no map.json (build one with rivermap-map build)");
    fs::create_directories(out);
    const char* inherited_tag = std::getenv("RIVERMAP_DDS_TAG");
    const std::string tag = inherited_tag ? inherited_tag : "rivermap-fleet-" + std::to_string(::getpid());
    const std::vector<std::pair<std::string, std::string>> env{{"RIVERMAP_DDS_TAG", tag}};

    std::vector<Boat> boats;
    std::string names;
    for (const auto& b : boat_args) {
      boats.push_back(parseBoat(b));
      names += (names.empty() ? "" : ",") + boats.back().name;
      rivermap::dataset::PassDataset::open(boats.back().pass);  // fail now, naming the folder, not in a child
    }
    auto startServer = [&] {
      return std::make_unique<rivermap::ChildProcess>(
          std::vector<std::string>{(bin / "rivermap-server").string(), map, "--dds-profile", profile, "--workers",
                                   std::to_string(workers), "--boats", names},
          env, (fs::path(out) / "server.log").string());
    };
    fs::remove(fs::path(out) / "server.log");
    auto server = startServer();
    std::fprintf(stderr, "rivermap-fleet: server on %s, %zu boats, DDS tag %s\n", map.c_str(), boats.size(), tag.c_str());
    for (auto& boat : boats) {
      std::vector<std::string> args{(bin / "rivermap-client").string(), boat.pass.string(), "--boat-id", boat.name,
                                    "--dds-profile", profile, "--rate", std::to_string(rate), "--every",
                                    std::to_string(every), "--first", std::to_string(boat.first), "--wait-server", "30",
                                    "-o", (fs::path(out) / (boat.name + ".tum")).string(), "-q",
                                    "--tiles", (fs::path(out) / (boat.name + "_tiles")).string()};
      if (frames) args.insert(args.end(), {"--frames", std::to_string(frames)});
      fs::remove(fs::path(out) / (boat.name + ".log"));
      boat.process = std::make_unique<rivermap::ChildProcess>(args, env, (fs::path(out) / (boat.name + ".log")).string());
    }
    const auto started = std::chrono::steady_clock::now();
    bool restarted = restart_after_s <= 0.0;
    for (;;) {
      bool any = false;
      for (auto& boat : boats) any = any || boat.process->running();
      if (!any) break;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (!restarted && elapsed >= restart_after_s) {
        std::fprintf(stderr, "rivermap-fleet: killing the server at %.1f s; back in %.1f s\n", elapsed, server_down_s);
        server->signal(SIGKILL);
        server->wait(5s);
        std::this_thread::sleep_for(std::chrono::duration<double>(server_down_s));
        server = startServer();
        restarted = true;
      }
      std::this_thread::sleep_for(100ms);
    }
    server->signal(SIGTERM);
    const int server_rc = server->wait(15s);

    int failures = server_rc == 0 ? 0 : 1;
    if (server_rc != 0) std::fprintf(stderr, "rivermap-fleet: the server exited with %d (see %s/server.log)\n", server_rc, out.c_str());
    std::printf("%-8s %-12s %7s %7s %7s %8s %9s %9s | %8s %8s %8s %8s %8s\n", "boat", "pass", "sweeps", "answers", "ok",
                "applied", "p50 [ms]", "p99 [ms]", "all [m]", "open", "short", "long", "vert");
    for (auto& boat : boats) {
      const int rc = boat.process->wait(1s);
      const fs::path tum = fs::path(out) / (boat.name + ".tum");
      if (rc != 0 || !fs::exists(tum)) {
        std::printf("%-8s failed with exit code %d (see %s/%s.log)\n", boat.name.c_str(), rc, out.c_str(), boat.name.c_str());
        ++failures;
        continue;
      }
      const auto pass = rivermap::dataset::PassDataset::open(boat.pass);
      const auto& lidar = pass.manifest().lidars.front().name;
      const auto est = rivermap::io::readTum(tum);
      const auto report = rivermap::eval::evaluate(pass.lidarGroundTruth(lidar), est, pass.labels());
      rivermap::eval::writeReportJson(fs::path(out) / (boat.name + ".eval.json"), report);
      const auto corrections = readCorrections(tum.string() + ".corrections.csv");
      using rivermap::eval::SectionGroup;
      std::printf("%-8s %-12s %7zu %7zu %7zu %8zu %9.1f %9.1f | %8.3f %8.3f %8.3f %8.3f %8.3f\n", boat.name.c_str(),
                  pass.manifest().pass.c_str(), est.size(), corrections.answered, corrections.ok, corrections.applied,
                  quantile(corrections.latency_ms, 0.5), quantile(corrections.latency_ms, 0.99),
                  rmseOf(report, SectionGroup::kAll), rmseOf(report, SectionGroup::kOpenSky),
                  rmseOf(report, SectionGroup::kShortCover), rmseOf(report, SectionGroup::kLongCover),
                  rmseOf(report, SectionGroup::kAll, true));
    }
    std::printf("ATE: horizontal RMSE per section kind (vert: vertical RMSE over the pass); latency: upload to answer\n");
    return failures ? 1 : 0;
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-fleet: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-fleet: %s\n", error.what());
    return 1;
  }
}
