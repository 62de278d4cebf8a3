// The live path at sensor rate: rivermap-replay sends a pass kept as Velodyne captures over loopback UDP (both
// LiDARs, data and position packets) and its GNSS log into a pty; the onboard runtime runs on the live sensor
// source (a receiver thread per LiDAR, the GNSS serial reader) in this process, without a shore server. The
// baseline is the same runtime on the recorded-pass source over the same sweeps, in the same process:
//   latency   sweep to pose p50 / p99 / max (live: from the sweep's last packet), CPU per sweep (this
//             process's user + system time over the sweeps: receivers, decoding, odometry; the replay is
//             another process), dropped sweeps;
//   memory    resident set (and the heap in use, mallinfo2) at the start, after the first minute and every
//             loop to --sweeps sweeps (36,000: an hour at 10 Hz), the pass played again and again by
//             rivermap-replay --loops on a clock that runs on (the boat jumps back to the start at each loop).
// Allocator: M_MMAP_THRESHOLD 256 MiB and M_TRIM_THRESHOLD 512 MiB, as rivermap-client sets them.
//   build/bin/bench_live --pass build/tests/onboard/tiny_capture/survey
#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "client/onboard/boat_config.hpp"
#include "client/onboard/live_sensor_source.hpp"
#include "client/onboard/onboard_runtime.hpp"
#include "client/onboard/recorded_pass_source.hpp"
#include "client/pipeline/online_localizer.hpp"
#include "shared/core/child_process.hpp"
#include "shared/core/clocks.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rivermap::onboard::OnboardRuntime;

struct Options {
  std::string pass;
  double seconds = 60.0;
  std::size_t sweeps = 36000;
  int port_offset = 400;
  bool skip_latency = false, skip_memory = false;
};

struct PhaseResult {
  std::size_t sweeps = 0, placed = 0, dropped = 0;
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0, cpu_ms_per_sweep = 0.0, wall_s = 0.0;
};

double cpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double residentMb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

/// What the program holds from malloc (in use, not what the allocator keeps for later) [MB].
double heapInUseMb() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd) / (1024.0 * 1024.0);
}

rivermap::onboard::RuntimeConfig runtimeConfig(const std::string& lidar) {
  rivermap::onboard::RuntimeConfig config;
  config.localizer.pass.lidar = lidar;
  config.localizer.pass.odometry.icp.metric = rivermap::registration::IcpMetric::kPointToPlane;  // as rivermap-client
  return config;
}

std::size_t dropped(const rivermap::onboard::SensorHealth& health) {
  std::size_t n = 0;
  for (const auto& lidar : health.lidars) n += lidar.sweeps_dropped;
  return n;
}

/// The client's loop (events, tick) until `done` says so; per-sweep work counted from the first event on.
template <typename Done, typename Each>
PhaseResult sail(rivermap::onboard::SensorSource& source, OnboardRuntime& boat, Done done, Each each_second) {
  rivermap::onboard::SensorEvent event;
  double cpu_start_s = -1.0, wall_start_s = 0.0, next_second_s = 0.0;
  while (!done()) {
    if (source.next(event, 0.05)) {
      if (cpu_start_s < 0.0) cpu_start_s = cpuSeconds(), wall_start_s = rivermap::steadySeconds();
      boat.handle(event);
    }
    boat.tick(source.health());
    if (rivermap::steadySeconds() >= next_second_s) next_second_s = rivermap::steadySeconds() + 1.0, each_second();
  }
  PhaseResult r;
  const auto& stats = boat.stats();
  r.sweeps = stats.sweeps, r.placed = stats.placed, r.dropped = dropped(source.health());
  r.p50_ms = stats.sweep_to_pose_ms.quantile(0.5), r.p99_ms = stats.sweep_to_pose_ms.quantile(0.99);
  r.max_ms = stats.sweep_to_pose_ms.max_ms();
  r.cpu_ms_per_sweep = r.sweeps ? 1e3 * (cpuSeconds() - cpu_start_s) / static_cast<double>(r.sweeps) : 0.0;
  r.wall_s = rivermap::steadySeconds() - wall_start_s;
  return r;
}

/// rivermap-replay playing the pass to the boat's ports (+ offset) and the pty; the live source on them.
class LiveRig {
 public:
  LiveRig(const rivermap::dataset::PassDataset& pass, const Options& o, std::vector<std::string> extra)
      : pty_(fs::temp_directory_path() / ("bench_live_" + std::to_string(::getpid()) + ".pty")),
        log_(fs::temp_directory_path() / ("bench_live_" + std::to_string(::getpid()) + ".replay.log")) {
    config_ = rivermap::onboard::boatConfigOf(pass, "vlp32c", o.port_offset);
    config_.gnss.kind = rivermap::onboard::LiveGnssSettings::Kind::kSerial;
    config_.gnss.serial.device = pty_;
    config_.gnss.serial.baud = 115200;
    std::vector<std::string> argv{fs::path(RIVERMAP_BIN_DIR) / "rivermap-replay", pass.folder().string(), "--nmea-pty",
                                  pty_.string(), "--port-offset", std::to_string(o.port_offset), "--start-after", "2", "-q"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    replay_ = std::make_unique<rivermap::ChildProcess>(argv, std::vector<std::pair<std::string, std::string>>{}, log_.string());
    for (int i = 0; i < 100 && !fs::exists(pty_); ++i) std::this_thread::sleep_for(50ms);
    if (!fs::exists(pty_)) throw std::runtime_error("rivermap-replay made no pty " + pty_.string() + " (see " + log_.string() + ")");
    source_ = std::make_unique<rivermap::onboard::LiveSensorSource>(rivermap::onboard::liveSettingsOf(config_));
  }
  ~LiveRig() {
    source_.reset();
    replay_->signal(SIGTERM);
    replay_->wait(5s);
  }
  rivermap::onboard::LiveSensorSource& source() { return *source_; }
  const rivermap::onboard::BoatConfig& config() const { return config_; }
  bool replayRunning() { return replay_->running(); }

 private:
  fs::path pty_, log_;
  rivermap::onboard::BoatConfig config_;
  std::unique_ptr<rivermap::ChildProcess> replay_;
  std::unique_ptr<rivermap::onboard::LiveSensorSource> source_;
};

PhaseResult runRecorded(const rivermap::dataset::PassDataset& pass, const Options& o) {
  OnboardRuntime boat(rivermap::pipeline::boatSetupOf(pass, "vlp32c"), pass.manifest().projection, runtimeConfig("vlp32c"),
                      nullptr, nullptr, nullptr, {});
  rivermap::onboard::RecordedPassSettings settings;
  settings.rate = 1.0;
  settings.max_frames = static_cast<std::size_t>(std::lround(o.seconds * 10.0));
  rivermap::onboard::RecordedPassSource source(pass, settings);
  return sail(source, boat, [&] { return source.finished(); }, [] {});
}

PhaseResult runLive(const rivermap::dataset::PassDataset& pass, const Options& o) {
  LiveRig rig(pass, o, {"--duration", std::to_string(o.seconds)});
  OnboardRuntime boat(rivermap::onboard::boatSetupOf(rig.config()), rig.config().projection, runtimeConfig("vlp32c"), nullptr,
                      nullptr, nullptr, {});
  double ended_s = -1.0;
  return sail(rig.source(), boat,
              [&] {
                if (ended_s < 0.0 && !rig.replayRunning()) ended_s = rivermap::steadySeconds();
                return ended_s >= 0.0 && rivermap::steadySeconds() > ended_s + 1.0;
              },
              [] {});
}

void printRow(const char* name, const PhaseResult& r) {
  std::printf("%-22s %7zu %7zu %7zu %8.1f %8.1f %8.1f %10.2f %8.1f\n", name, r.sweeps, r.placed, r.dropped, r.p50_ms, r.p99_ms,
              r.max_ms, r.cpu_ms_per_sweep, r.wall_s);
}

void latencyTable(const rivermap::dataset::PassDataset& pass, const Options& o) {
  std::printf("\nlatency at sensor rate, the first %.0f s of the pass (no shore server)\n", o.seconds);
  std::printf("%-22s %7s %7s %7s %8s %8s %8s %10s %8s\n", "path", "sweeps", "placed", "dropped", "p50[ms]", "p99[ms]", "max[ms]",
              "CPU/sweep", "wall[s]");
  std::fflush(stdout);
  const PhaseResult recorded = runRecorded(pass, o);
  printRow("recorded (file)", recorded);
  std::fflush(stdout);
  const PhaseResult live = runLive(pass, o);
  printRow("live (UDP + pty)", live);
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  std::printf("%-22s %7s %7s %7s %8.2f %8.2f %8.2f %10.2f\n", "ratio live/recorded", "", "", "", ratio(live.p50_ms, recorded.p50_ms),
              ratio(live.p99_ms, recorded.p99_ms), ratio(live.max_ms, recorded.max_ms),
              ratio(live.cpu_ms_per_sweep, recorded.cpu_ms_per_sweep));
  std::printf("(recorded: from the sweep's availability to its pose, one LiDAR read; live: from its last packet, "
              "both LiDARs received and decoded)\n");
}

void memoryTable(const rivermap::dataset::PassDataset& pass, const Options& o) {
  const std::size_t per_loop = pass.frames("vlp32c").size();
  const std::size_t loops = per_loop ? (o.sweeps + per_loop - 1) / per_loop + 1 : 1;
  std::printf("\nmemory of the live path over %zu sweeps (the pass, %zu sweeps, played up to %zu times)\n", o.sweeps, per_loop, loops);
  const double rss_before_mb = residentMb();
  LiveRig rig(pass, o, {"--loops", std::to_string(loops)});
  OnboardRuntime boat(rivermap::onboard::boatSetupOf(rig.config()), rig.config().projection, runtimeConfig("vlp32c"), nullptr,
                      nullptr, nullptr, {});
  std::printf("%8s %8s %8s %8s %9s %10s %8s\n", "sweeps", "placed", "dropped", "epochs", "RSS[MB]", "heap[MB]", "mode");
  double rss_minute_mb = 0.0, rss_pass_mb = 0.0;
  std::size_t next_report = 600;
  const auto report = [&] {
    const auto& s = boat.stats();
    if (s.sweeps < next_report) return;
    const double rss_mb = residentMb();
    if (next_report == 600) rss_minute_mb = rss_mb;
    if (next_report == per_loop) rss_pass_mb = rss_mb;
    const auto health = rig.source().health();
    std::printf("%8zu %8zu %8zu %8zu %9.1f %10.1f %8s\n", s.sweeps, s.placed, dropped(health), health.gnss.epochs, rss_mb,
                heapInUseMb(), rivermap::onboard::toString(boat.mode()));
    std::fflush(stdout);
    next_report = next_report == 600 ? per_loop : next_report + per_loop;
  };
  const PhaseResult r = sail(rig.source(), boat, [&] { return boat.stats().sweeps >= o.sweeps || !rig.replayRunning(); }, report);
  const double rss_end_mb = residentMb();
  const auto growth = [&](double from_mb) { return from_mb > 0.0 ? 100.0 * (rss_end_mb - from_mb) / from_mb : 0.0; };
  std::printf("RSS before the live path %.1f MB; after the first minute (600 sweeps) %.1f MB; after the first pass (%zu) "
              "%.1f MB; after %zu sweeps %.1f MB: growth %+.1f %% since the first minute, %+.1f %% since the first pass\n",
              rss_before_mb, rss_minute_mb, per_loop, rss_pass_mb, r.sweeps, rss_end_mb, growth(rss_minute_mb), growth(rss_pass_mb));
  std::printf("sweep to pose p50 %.1f ms, p99 %.1f ms, max %.1f ms; CPU %.2f ms per sweep; %zu dropped; %.0f s\n", r.p50_ms, r.p99_ms,
              r.max_ms, r.cpu_ms_per_sweep, r.dropped, r.wall_s);
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_live: the live path (rivermap-replay's UDP packets and pty, the live sensor source, the onboard "
               "runtime) against the recorded-pass source on the same pass: latency, CPU per sweep, dropped sweeps, "
               "and resident memory over an hour of sweeps."};
  Options o;
  app.add_option("--pass", o.pass, "a pass kept as Velodyne captures (rivermap-sim --lidar-format capture)")->required();
  app.add_option("--seconds", o.seconds, "latency: seconds of the pass played")->capture_default_str();
  app.add_option("--sweeps", o.sweeps, "memory: sweeps of the live path (36000: an hour at 10 Hz)")->capture_default_str();
  app.add_option("--port-offset", o.port_offset, "added to the pass's LiDAR ports")->capture_default_str();
  app.add_flag("--skip-latency", o.skip_latency, "only the memory run");
  app.add_flag("--skip-memory", o.skip_memory, "only the latency table");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto pass = rivermap::dataset::PassDataset::open(o.pass);
    std::printf("bench_live: %s, odometry on vlp32c; allocator M_MMAP_THRESHOLD 256 MiB, M_TRIM_THRESHOLD 512 MiB; %u cores\n",
                o.pass.c_str(), std::thread::hardware_concurrency());
    if (!o.skip_latency) latencyTable(pass, o);
    if (!o.skip_memory) memoryTable(pass, o);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_live: %s\n", error.what());
    return 1;
  }
  return 0;
}
