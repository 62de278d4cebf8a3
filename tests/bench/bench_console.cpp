// The shore console under a fleet's telemetry: rivermap-console (a separate process) while N simulated boats
// publish BoatPose at --pose-hz and BoatStatus at 1 Hz over loopback DDS. Prints the delay from a pose
// sample's stamp to the WebSocket message that carries it (p50 / p99), the console's CPU, and, when Chromium
// and the page's node_modules are there, the page's frame time and message cost in a real browser. Baseline, in
// the same run on the same samples: a plain DDS reader in its own process (this program with --dds-reader),
// so the ratio is what the console's path adds to DDS delivery.
// Allocator: glibc's defaults in every process (neither the console nor this benchmark calls mallopt).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "rivermap/status.h"
#include "shared/core/child_process.hpp"
#include "shared/core/clocks.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "tests/support/console_process.hpp"
#include "tests/support/console_websocket.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kProfile = RIVERMAP_SOURCE_DIR "/deploy/dds/loopback.xml";

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

// utime + stime of a process, in seconds.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; fields >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) {
      stime = std::stod(field);
      break;
    }
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// The fleet: one participant publishing every boat's pose and status (keyed by boat id, as a real fleet's).
class FleetLoad {
 public:
  FleetLoad(std::size_t boats, double pose_hz) : participant_(0, rivermap::dds::loadProfile(kProfile)), boats_(boats), pose_hz_(pose_hz) {
    // The console reads every boat's partition ("boat/*"): one of them carries the whole load.
    pose_ = participant_.createWriter(rivermap::dds::Topic::kBoatPose, rivermap::dds::boatPartition("bench"));
    status_ = participant_.createWriter(rivermap::dds::Topic::kBoatStatus, rivermap::dds::boatPartition("bench"));
    server_ = participant_.createWriter(rivermap::dds::Topic::kServerStatus, rivermap::dds::kFleetPartition);
  }

  // Each boat publishes at its own phase of the period, as boats that are not synchronised do.
  void run(const std::atomic<bool>& stop) {
    const double slot_s = 1.0 / (pose_hz_ * static_cast<double>(boats_));
    double next_s = rivermap::steadySeconds(), next_status_s = next_s;
    bool status_round = true;
    for (std::size_t slot = 0; !stop.load(); ++slot) {
      const std::size_t boat = slot % boats_, tick = slot / boats_;
      if (boat == 0) {
        status_round = rivermap::steadySeconds() >= next_status_s;
        if (status_round) {
          publishServer();
          next_status_s += 1.0;
        }
      }
      publish(boat, tick, status_round);
      next_s += slot_s;
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next_s - rivermap::steadySeconds())));
    }
  }
  std::size_t posesSent() const { return poses_sent_; }

 private:
  void publishServer() {
    rivermap_msg_ServerStatus server{};
    rivermap::dds::copyBounded(server.server_id, "bench");
    server.stamp = rivermap::dds::toStamp(rivermap::utcSeconds());
    dds_write(server_, &server);
  }

  void publish(std::size_t b, std::size_t tick, bool status_due) {
    rivermap_msg_BoatPose pose{};
    rivermap::dds::copyBounded(pose.boat_id, "boat-" + std::to_string(b));
    rivermap::dds::copyBounded(pose.frame_id, "map");
    pose.stamp = rivermap::dds::toStamp(rivermap::utcSeconds());
    const double t_s = static_cast<double>(tick) / pose_hz_;
    pose.pose.pose.position_m[0] = 20.0 * static_cast<double>(b) + 2.5 * t_s;  // 2.5 m/s along x, a lane per boat
    pose.pose.pose.position_m[1] = 5.0 * static_cast<double>(b % 10);
    pose.pose.pose.orientation_xyzw[3] = 1.0;
    pose.pose.covariance[0] = pose.pose.covariance[7] = 0.01;
    pose.mode = b % 3 == 0 ? rivermap_msg_MODE_INDOOR : rivermap_msg_MODE_OUTDOOR;
    pose.gnss_quality = b % 3 == 0 ? 5 : 4;
    dds_write(pose_, &pose);
    ++poses_sent_;
    if (!status_due) return;
    rivermap_msg_BoatStatus status{};
    rivermap::dds::copyBounded(status.boat_id, "boat-" + std::to_string(b));
    status.stamp = pose.stamp;
    status.pose = pose.pose;
    status.mode = pose.mode;
    status.gnss_quality = pose.gnss_quality;
    status.last_correction_age_s = 3.0;
    dds_write(status_, &status);
  }

  rivermap::dds::Participant participant_;
  std::size_t boats_;
  double pose_hz_;
  dds_entity_t pose_ = 0, status_ = 0, server_ = 0;
  std::size_t poses_sent_ = 0;
};

// Delays of the poses as a WebSocket client of the console sees them: arrival minus the sample's stamp, once
// per new stamp of each boat.
std::vector<double> followWebSocket(unsigned short port, const std::atomic<bool>& stop, std::size_t* messages) {
  rivermap::test::ConsoleWebSocket ws(port);
  std::map<std::string, double> last_stamp;
  std::vector<double> delays_ms;
  while (!stop.load()) {
    const std::string text = ws.read();
    const double now_s = rivermap::utcSeconds();
    ++*messages;
    const auto message = nlohmann::json::parse(text);
    for (const auto& boat : message["boats"]) {
      if (!boat["pose"].is_object()) continue;
      const double stamp_s = boat["pose"]["stamp_utc_s"].get<double>();
      double& last = last_stamp[boat["boat_id"].get<std::string>()];
      if (stamp_s > last) delays_ms.push_back(1e3 * (now_s - stamp_s));
      last = stamp_s;
    }
  }
  ws.close();
  return delays_ms;
}

// --dds-reader: the baseline. Takes every pose for `seconds` and prints its delays' p50 and p99 in ms.
int runDdsReader(double seconds) {
  rivermap::dds::Participant participant(0, rivermap::dds::loadProfile(kProfile));
  const dds_entity_t reader = participant.createReader(rivermap::dds::Topic::kBoatPose, rivermap::dds::kEveryBoatPartition);
  std::vector<double> delays_ms;
  void* samples[64] = {nullptr};
  dds_sample_info_t infos[64];
  const double until_s = rivermap::steadySeconds() + seconds;
  while (rivermap::steadySeconds() < until_s) {
    for (int n; (n = dds_take(reader, samples, infos, 64, 64)) > 0;) {
      const double now_s = rivermap::utcSeconds();
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data)
          delays_ms.push_back(1e3 * (now_s - rivermap::dds::toSeconds(static_cast<rivermap_msg_BoatPose*>(samples[i])->stamp)));
      dds_return_loan(reader, samples, n);
    }
    std::this_thread::sleep_for(1ms);
  }
  std::printf("%zu %.3f %.3f\n", delays_ms.size(), quantile(delays_ms, 0.5), quantile(delays_ms, 0.99));
  return 0;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_console: rivermap-console under N boats' telemetry (BoatPose at --pose-hz, BoatStatus at 1 Hz)\n"
               "over loopback DDS: the delay from a pose's stamp to its WebSocket message (p50 / p99) against a plain\n"
               "DDS reader in its own process (the baseline, same samples), the console's CPU, and the page's frame\n"
               "time in Chromium (Playwright) when it is there. Example: build/bin/bench_console --boats 50"};
  std::size_t boats = 50;
  double pose_hz = 10.0, seconds = 20.0, warmup_s = 3.0;
  bool dds_reader = false, no_browser = false;
  app.add_option("--boats", boats, "simulated boats")->capture_default_str();
  app.add_option("--pose-hz", pose_hz, "poses per second per boat")->capture_default_str();
  app.add_option("--seconds", seconds, "measured duration")->capture_default_str();
  app.add_option("--warmup", warmup_s, "load before measuring (discovery, first snapshot) [s]")->capture_default_str();
  app.add_flag("--no-browser", no_browser, "skip the page's frame time");
  app.add_flag("--dds-reader", dds_reader, "internal: run as the baseline DDS reader for --seconds");
  CLI11_PARSE(app, argc, argv);
  if (dds_reader) return runDdsReader(seconds);

  const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
  const fs::path work = fs::temp_directory_path() / ("bench_console_" + std::to_string(::getpid()));
  fs::create_directories(work);
  const std::string tag = "rivermap-bench-console-" + std::to_string(::getpid());
  ::setenv("RIVERMAP_DDS_TAG", tag.c_str(), 1);
  const std::vector<std::pair<std::string, std::string>> env{{"RIVERMAP_DDS_TAG", tag}};
  rivermap::ChildProcess console({(bin / "rivermap-console").string(), "--dds-profile", kProfile, "--port", "0"}, env,
                                 (work / "console.log").string());
  const unsigned short port = rivermap::test::waitForConsolePort(work / "console.log", console);
  if (port == 0) {
    std::fprintf(stderr, "bench_console: rivermap-console did not start: %s\n", readAll(work / "console.log").c_str());
    return 1;
  }
  std::atomic<bool> stop_load{false}, stop_ws{false};
  FleetLoad load(boats, pose_hz);
  std::thread loader([&] { load.run(stop_load); });
  std::this_thread::sleep_for(std::chrono::duration<double>(warmup_s));

  rivermap::ChildProcess baseline({(bin / "bench_console").string(), "--dds-reader", "--seconds", std::to_string(seconds)}, env,
                                  (work / "baseline.txt").string());
  std::size_t messages = 0;
  std::vector<double> ws_delays_ms;
  std::thread follower([&] { ws_delays_ms = followWebSocket(port, stop_ws, &messages); });
  rivermap::ChildProcess* page = nullptr;
  std::unique_ptr<rivermap::ChildProcess> page_process;
  const fs::path web = RIVERMAP_SOURCE_DIR "/server/console/web";
  if (!no_browser && fs::exists("/usr/bin/chromium") && fs::exists(web / "node_modules/playwright-core")) {
    page_process = std::make_unique<rivermap::ChildProcess>(
        std::vector<std::string>{"/usr/bin/env", "node", RIVERMAP_SOURCE_DIR "/tests/bench/bench_console_page.mjs", web.string(),
                                 "http://127.0.0.1:" + std::to_string(port) + "/", std::to_string(seconds)},
        env, (work / "page.json").string());
    page = page_process.get();
  }
  const double cpu_start_s = cpuSeconds(console.pid()), wall_start_s = rivermap::steadySeconds();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double cpu_s = cpuSeconds(console.pid()) - cpu_start_s, wall_s = rivermap::steadySeconds() - wall_start_s;
  stop_ws = true;
  follower.join();
  baseline.wait(30s);
  if (page) page->wait(60s);
  stop_load = true;
  loader.join();
  console.signal(SIGTERM);
  const int console_rc = console.wait(10s);

  std::size_t base_count = 0;
  double base_p50 = std::nan(""), base_p99 = std::nan("");
  std::istringstream(readAll(work / "baseline.txt")) >> base_count >> base_p50 >> base_p99;
  const double p50 = quantile(ws_delays_ms, 0.5), p99 = quantile(ws_delays_ms, 0.99);
  std::printf("bench_console: %zu boats, poses at %.0f Hz (%.0f samples/s), status at 1 Hz, %.0f s measured, glibc malloc defaults\n",
              boats, pose_hz, static_cast<double>(boats) * pose_hz, seconds);
  std::printf("%-44s %10s %10s %10s\n", "path", "poses", "p50 [ms]", "p99 [ms]");
  std::printf("%-44s %10zu %10.1f %10.1f\n", "DDS reader, own process (baseline)", base_count, base_p50, base_p99);
  std::printf("%-44s %10zu %10.1f %10.1f\n", "rivermap-console WebSocket", ws_delays_ms.size(), p50, p99);
  std::printf("%-44s %10s %10.1f %10.1f\n", "ratio console / baseline", "", p50 / base_p50, p99 / base_p99);
  std::printf("console: %.1f %% of one core, %zu WebSocket messages (%.1f per s); exit code %d\n", 100.0 * cpu_s / wall_s,
              messages, static_cast<double>(messages) / wall_s, console_rc);
  if (page) {
    try {
      const auto stats = nlohmann::json::parse(readAll(work / "page.json"));
      std::printf("page (Chromium headless): frame time p50 %.1f ms, p99 %.1f ms; message applied in p50 %.2f ms, p99 %.2f ms; "
                  "%d boats drawn\n",
                  stats["frame_p50_ms"].get<double>(), stats["frame_p99_ms"].get<double>(), stats["apply_p50_ms"].get<double>(),
                  stats["apply_p99_ms"].get<double>(), stats["boats_drawn"].get<int>());
    } catch (const std::exception& error) {
      std::printf("page: not measured (%s): %s\n", error.what(), readAll(work / "page.json").c_str());
    }
  } else {
    std::printf("page: not measured (--no-browser, or no /usr/bin/chromium or page node_modules)\n");
  }
  fs::remove_all(work);
  return console_rc == 0 && !ws_delays_ms.empty() && base_count > 0 ? 0 : 1;
}
