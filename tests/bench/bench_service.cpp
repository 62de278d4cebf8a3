// The shore server under load: rivermap-server (a separate process, --workers 2 on this 2-core machine) on a
// map, and 1, 10 and 50 simulated boats uploading real sweeps of a pass over loopback DDS, each at
// --upload-hz. Prints, per fleet size, the offered and answered requests per second, the answers by status,
// the latency p50 / p99 from upload to answer as the boat sees it, and the bytes per upload and correction.
// The boats share one DDS participant, each with its upload writer in its own partition (boat/<id>).
// --secure: the same fleets again against a server with DDS Security (a PKI made by rivermap-pki; the bench
// is enrolled as a "simulator", the one role that may publish as any boat) and the ratio secure / plain.
// --flood: one more boat at 100 times --upload-hz beside --flood-boats boats, against their unloaded run.
// --two-servers: the same fleets again against two servers on two regions (split at the median x of the
// scans' priors, --workers / 2 threads each), and the ratio two / one. CPU: the servers' user + system time
// over each fleet's run, in cores.
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "shared/core/child_process.hpp"
#include "shared/dds/service_topics.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/scan_codec.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Scan {
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_sensor;
  std::vector<std::int16_t> xyz_q;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}


struct Row {
  std::size_t boats = 0;
  double offered_per_s = 0.0, answered_per_s = 0.0, p50_ms = 0.0, p99_ms = 0.0;
  std::map<int, std::size_t> by_status;
  std::size_t lost = 0;
  double server_cpu_cores = 0.0;  ///< all servers' CPU time over the run / its duration
  // The flooding boat, when there is one (not in the figures above)
  std::size_t flood_sent = 0, flood_answered = 0, flood_throttle_notices = 0;
};

struct BenchSettings {
  std::string map;
  std::size_t workers = 2;
  double upload_hz = 1.0;
  std::vector<std::string> server_args;  ///< more rivermap-server options
  std::vector<std::string> regions;      ///< one server per region (--region X0:Y0:X1:Y1); empty: one server, whole map
};

// User + system CPU seconds of a process so far (/proc/<pid>/stat), or 0 when unreadable.
double cpuSecondsOf(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {  // fields 14 and 15: utime, stime in clock ticks
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// One rivermap-server (plain or secure) and the bench's participant, whose writers upload as the boats.
class ServiceBench {
 public:
  ServiceBench(const BenchSettings& settings, const std::vector<Scan>& pool, const rivermap::dds::Matrix6d& covariance,
               const std::filesystem::path& server_identity, const std::filesystem::path& bench_identity)
      : settings_(settings), pool_(pool), covariance_(covariance) {
    const std::string tag = "rivermap-bench-service-" + std::to_string(::getpid()) + (bench_identity.empty() ? "" : "-secure");
    ::setenv("RIVERMAP_DDS_TAG", tag.c_str(), 1);
    const std::string profile = RIVERMAP_SOURCE_DIR "/deploy/dds/loopback.xml";
    const std::vector<std::string> regions = settings.regions.empty() ? std::vector<std::string>{""} : settings.regions;
    const std::size_t workers = std::max<std::size_t>(1, settings.workers / regions.size());
    for (std::size_t r = 0; r < regions.size(); ++r) {
      std::vector<std::string> argv{std::string(RIVERMAP_BIN_DIR) + "/rivermap-server", settings.map, "--dds-profile", profile,
                                    "--workers", std::to_string(workers), "-q", "--server-id", "bench-server-" + std::to_string(r)};
      if (!regions[r].empty()) argv.insert(argv.end(), {"--region", regions[r]});
      if (!server_identity.empty()) argv.insert(argv.end(), {"--security", server_identity.string()});
      argv.insert(argv.end(), settings.server_args.begin(), settings.server_args.end());
      servers_.push_back(
          std::make_unique<rivermap::ChildProcess>(argv, std::vector<std::pair<std::string, std::string>>{{"RIVERMAP_DDS_TAG", tag}}));
    }
    participant_ = std::make_unique<rivermap::dds::Participant>(0, rivermap::dds::loadProfile(profile), bench_identity);
    reader_ = participant_->createReader(rivermap::dds::Topic::kCorrection, rivermap::dds::kEveryBoatPartition);
    status_reader_ = participant_->createReader(rivermap::dds::Topic::kServerStatus, rivermap::dds::kFleetPartition);
  }
  ~ServiceBench() {
    participant_.reset();
    for (auto& server : servers_) server->signal(SIGTERM);
    for (auto& server : servers_) server->wait(15s);
  }

  /// True once every server has published its status.
  bool waitForServer() {
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    std::set<std::string> up;
    for (const auto until = Clock::now() + 30s; Clock::now() < until; std::this_thread::sleep_for(50ms)) {
      while (dds_take(status_reader_, samples, &info, 1, 1) > 0) {
        if (info.valid_data) up.insert(static_cast<const rivermap_msg_ServerStatus*>(samples[0])->server_id);
        dds_return_loan(status_reader_, samples, 1);
        samples[0] = nullptr;
      }
      if (up.size() >= servers_.size()) return true;
    }
    return false;
  }
  double serversCpuSeconds() const {
    double total = 0.0;
    for (const auto& server : servers_) total += cpuSecondsOf(server->pid());
    return total;
  }
  /// Every boat's writer before the clock starts: a writer made later would miss its first uploads.
  void prepareBoats(std::size_t boats) {
    for (std::size_t b = 0; b < boats; ++b) writerOf(boatName(b));
    writerOf(kFlooder);
    std::this_thread::sleep_for(1s);
  }

  /// `boats` boats at upload_hz for `seconds`, plus `flooders` (0 or 1) boat at 100 times that.
  Row run(std::size_t boats, double seconds, std::size_t flooders = 0) {
    Row row;
    row.boats = boats;
    in_flight_.clear();
    latency_ms_.clear();
    std::size_t offered = 0;
    const double cpu_start_s = serversCpuSeconds();
    const auto start = Clock::now();
    const auto end = start + std::chrono::duration<double>(seconds);
    const double period_s = 1.0 / settings_.upload_hz, flood_period_s = period_s / 100.0;
    std::vector<double> next_s(boats);
    for (std::size_t b = 0; b < boats; ++b) next_s[b] = period_s * static_cast<double>(b) / static_cast<double>(boats);
    double next_flood_s = 0.0;
    while (Clock::now() < end) {
      const double now_s = std::chrono::duration<double>(Clock::now() - start).count();
      for (std::size_t b = 0; b < boats; ++b) {
        if (now_s < next_s[b]) continue;
        next_s[b] += period_s;
        if (upload(boatName(b))) ++offered;
      }
      while (flooders > 0 && now_s >= next_flood_s) {
        next_flood_s += flood_period_s;
        if (upload(kFlooder)) ++row.flood_sent;
      }
      drain(row);
      std::this_thread::sleep_for(2ms);
    }
    for (const auto grace = Clock::now() + 5s; !in_flight_.empty() && Clock::now() < grace; std::this_thread::sleep_for(5ms))
      drain(row);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    row.server_cpu_cores = (serversCpuSeconds() - cpu_start_s) / elapsed;
    std::size_t answered = 0;
    for (const auto& [status, count] : row.by_status) answered += count;
    row.offered_per_s = static_cast<double>(offered) / seconds;
    row.answered_per_s = static_cast<double>(answered - row.by_status[rivermap_msg_CORRECTION_BUSY]) / elapsed;
    row.lost = in_flight_.size();
    row.p50_ms = quantile(latency_ms_, 0.5);
    row.p99_ms = quantile(latency_ms_, 0.99);
    std::this_thread::sleep_for(2s);  // let the server's queue empty between runs
    drain(row);
    return row;
  }
  std::size_t uploadsSent() const { return uploads_sent_; }
  /// The server's resident memory now and at its peak [MiB] (/proc), or -1 when unreadable.
  std::pair<double, double> serverMemoryMib() const {
    std::ifstream status("/proc/" + std::to_string(servers_.front()->pid()) + "/status");
    double rss_kib = -1.0, peak_kib = -1.0;
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmRSS:", 0) == 0) rss_kib = std::stod(line.substr(6));
      if (line.rfind("VmHWM:", 0) == 0) peak_kib = std::stod(line.substr(6));
    }
    return {rss_kib / 1024.0, peak_kib / 1024.0};
  }
  std::size_t uploadBytes() const { return upload_bytes_; }

 private:
  static constexpr const char* kFlooder = "boat-flood";
  static std::string boatName(std::size_t b) { return "boat-" + std::to_string(b + 1); }

  dds_entity_t writerOf(const std::string& boat) {
    auto found = writers_.find(boat);
    if (found == writers_.end())
      found = writers_.emplace(boat, participant_->createWriter(rivermap::dds::Topic::kScanUpload, rivermap::dds::boatPartition(boat))).first;
    return found->second;
  }
  bool upload(const std::string& boat) {
    const Scan& scan = pool_[(request_id_ + 7) % pool_.size()];
    rivermap_msg_ScanUpload upload{};
    rivermap::dds::copyBounded(upload.boat_id, boat);
    upload.request_id = ++request_id_;
    upload.scan_stamp = rivermap::dds::toStamp(scan.stamp_s);
    rivermap::dds::toMessage(scan.T_map_sensor, covariance_, upload.prior);
    upload.scale_m = rivermap::dds::kDefaultScanScale_m;
    upload.xyz_q._buffer = const_cast<std::int16_t*>(scan.xyz_q.data());
    upload.xyz_q._length = upload.xyz_q._maximum = static_cast<std::uint32_t>(scan.xyz_q.size());
    if (boat != kFlooder) in_flight_[{boat, upload.request_id}] = Clock::now();  // most of its uploads go unanswered
    if (dds_write(writerOf(boat), &upload) != DDS_RETCODE_OK) return false;
    ++uploads_sent_;
    upload_bytes_ += sizeof(rivermap_msg_ScanUpload) - sizeof(upload.xyz_q) + 4 + 2 * scan.xyz_q.size();
    return true;
  }
  void drain(Row& row) {
    void* samples[32] = {nullptr};
    dds_sample_info_t infos[32];
    for (int n = 0; (n = dds_take(reader_, samples, infos, 32, 32)) > 0;) {
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto& c = *static_cast<const rivermap_msg_Correction*>(samples[i]);
        const bool flooder = std::string(c.boat_id) == kFlooder;
        if (flooder) {
          ++(std::string(c.reason).rfind("throttled", 0) == 0 ? row.flood_throttle_notices : row.flood_answered);
          continue;
        }
        const auto found = in_flight_.find({c.boat_id, c.request_id});
        if (found == in_flight_.end()) continue;
        if (c.status != rivermap_msg_CORRECTION_BUSY)  // a busy answer is instant and says nothing of matching
          latency_ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - found->second).count());
        in_flight_.erase(found);
        ++row.by_status[c.status];
      }
      dds_return_loan(reader_, samples, n);
    }
  }

  BenchSettings settings_;
  const std::vector<Scan>& pool_;
  rivermap::dds::Matrix6d covariance_;
  std::vector<std::unique_ptr<rivermap::ChildProcess>> servers_;
  std::unique_ptr<rivermap::dds::Participant> participant_;
  dds_entity_t reader_ = 0, status_reader_ = 0;
  std::map<std::string, dds_entity_t> writers_;
  std::map<std::pair<std::string, std::uint32_t>, Clock::time_point> in_flight_;
  std::vector<double> latency_ms_;
  std::uint32_t request_id_ = 0;
  std::size_t uploads_sent_ = 0, upload_bytes_ = 0;
};

void printHeader() {
  std::printf("%6s %10s %10s %10s %8s %8s %8s %8s %10s %10s %6s\n", "boats", "offered/s", "answered/s", "ok", "degen.", "fail",
              "busy", "lost", "p50 [ms]", "p99 [ms]", "CPU");
}

void printRow(Row& r) {
  std::printf("%6zu %10.1f %10.1f %10zu %8zu %8zu %8zu %8zu %10.1f %10.1f %6.2f\n", r.boats, r.offered_per_s, r.answered_per_s,
              r.by_status[rivermap_msg_CORRECTION_OK], r.by_status[rivermap_msg_CORRECTION_DEGENERATE],
              r.by_status[rivermap_msg_CORRECTION_FAILED] + r.by_status[rivermap_msg_CORRECTION_NO_MAP],
              r.by_status[rivermap_msg_CORRECTION_BUSY], r.lost, r.p50_ms, r.p99_ms, r.server_cpu_cores);
  std::fflush(stdout);
}

std::vector<std::size_t> fleetSizes(const std::string& list) {
  std::vector<std::size_t> sizes;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) sizes.push_back(std::stoul(item));
  return sizes;
}

// A PKI in a temporary folder: the server "shore" and the bench, enrolled as a simulator.
std::filesystem::path makeBenchPki() {
  const std::filesystem::path pki = std::filesystem::temp_directory_path() / ("rivermap_bench_pki_" + std::to_string(::getpid()));
  std::filesystem::remove_all(pki);
  const std::string tool = std::string(RIVERMAP_BIN_DIR) + "/rivermap-pki";
  for (const std::vector<std::string>& step : {std::vector<std::string>{tool, "init", pki.string()},
                                               {tool, "enrol", pki.string(), "server", "shore"},
                                               {tool, "enrol", pki.string(), "simulator", "bench"}}) {
    rivermap::ChildProcess run(step, {});
    if (run.wait(60s) != 0) throw std::runtime_error("rivermap-pki " + step[1] + " failed");
  }
  return pki;
}

double ratio(double a, double b) { return b > 0.0 ? a / b : 0.0; }

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_service: relocalizations per second one rivermap-server sustains for 1, 10, 50 and 200 boats, with\n"
               "latency p50 / p99, the servers' CPU and the bytes per upload and per correction; --secure: the same with DDS\n"
               "Security, and the ratio; --two-servers: two servers on two regions, and the ratio; --flood: one boat at 100x\n"
               "the rate beside the others. Example:\n"
               "  build/bin/bench_service --map out/demo/map_gt --pass out/demo/navigation --secure --flood"};
  std::string pass_dir, fleets = "1,10,50,200";
  BenchSettings settings;
  double seconds = 20.0, prior_sigma_m = 0.5;
  std::size_t scans = 60, flood_boats = 10;
  bool secure = false, flood = false, two_servers = false;
  app.add_option("--map", settings.map, "map folder")->required();
  app.add_option("--pass", pass_dir, "pass whose sweeps (and ground truth, for the priors) the boats upload")->required();
  app.add_option("--fleets", fleets, "comma-separated fleet sizes")->capture_default_str();
  app.add_option("--seconds", seconds, "duration of each fleet size")->capture_default_str();
  app.add_option("--upload-hz", settings.upload_hz, "uploads per second per boat (the default client: 0.1)")->capture_default_str();
  app.add_option("--scans", scans, "distinct sweeps the boats cycle through")->capture_default_str();
  app.add_option("--prior-sigma", prior_sigma_m, "prior sigma and perturbation scale [m] (yaw: 2 deg per 0.5 m)")->capture_default_str();
  app.add_option("--workers", settings.workers, "server worker threads")->capture_default_str();
  app.add_flag("--secure", secure, "also run every fleet against a server with DDS Security, and print secure / plain");
  app.add_flag("--flood", flood, "also run --flood-boats boats with and without one more boat at 100x --upload-hz");
  app.add_option("--flood-boats", flood_boats, "boats beside the flooding one")->capture_default_str();
  app.add_flag("--two-servers", two_servers, "also run every fleet against two servers on two regions (--workers / 2 each), and print two / one");
  CLI11_PARSE(app, argc, argv);

  const auto pass = rivermap::dataset::PassDataset::open(pass_dir);
  const auto& lidar = pass.manifest().lidars.front().name;
  const auto truth = pass.lidarGroundTruth(lidar);
  const auto& frames = pass.frames(lidar);
  std::vector<Scan> pool;
  rivermap::io::LidarCloud cloud;
  std::vector<Eigen::Vector3d> points, sampled;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sigma_yaw = prior_sigma_m * (2.0 * M_PI / 180.0) / 0.5;
  for (std::size_t k = 0; k < scans; ++k) {
    const std::size_t i = (k * frames.size()) / scans;
    pass.loadFrame(lidar, i, cloud);
    points.clear();
    for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
    rivermap::dds::downsampleForUpload(points, 0.25, 8000, sampled);
    Scan scan;
    scan.stamp_s = frames[i].stamp_s;
    scan.T_map_sensor = truth[std::min(i, truth.size() - 1)].T_map_frame;
    scan.T_map_sensor.translation() += prior_sigma_m * Eigen::Vector3d(noise(rng), noise(rng), 0.0);
    scan.T_map_sensor.linear() = Eigen::AngleAxisd(sigma_yaw * noise(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                                 scan.T_map_sensor.linear();
    rivermap::dds::encodeScan(sampled, rivermap::dds::kDefaultScanScale_m, scan.xyz_q);
    pool.push_back(std::move(scan));
  }
  rivermap::dds::Matrix6d covariance = rivermap::dds::Matrix6d::Zero();
  covariance.diagonal() << prior_sigma_m * prior_sigma_m, prior_sigma_m * prior_sigma_m, 0.05 * 0.05, 0.035 * 0.035,
      0.035 * 0.035, sigma_yaw * sigma_yaw;
  // The server's throttle admits each boat at the fleet's own rate (and a burst); the flooding boat exceeds it.
  settings.server_args = {"--max-upload-hz", std::to_string(std::max(1.0, settings.upload_hz)), "--upload-burst", "3"};
  const std::vector<std::size_t> sizes = fleetSizes(fleets);
  const std::size_t most_boats = std::max(flood ? flood_boats : 0, *std::max_element(sizes.begin(), sizes.end()));

  std::printf("map %s, pass %s: %zu scans cycled, prior sigma %.2f m / %.1f deg, server --workers %zu, %.2f uploads/s per boat\n",
              settings.map.c_str(), pass_dir.c_str(), pool.size(), prior_sigma_m, sigma_yaw * 180.0 / M_PI, settings.workers,
              settings.upload_hz);
  std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB (bench); the server sets 64MiB / 256MiB\n");
  std::vector<Row> plain_rows, secure_rows, two_rows;
  Row unloaded, flooded;
  std::pair<double, double> memory_before_flood{-1, -1}, memory_after_flood{-1, -1};
  std::size_t uploads_sent = 0, upload_bytes = 0;
  // The fleets against one server; false when it never said it was up.
  auto runFleets = [&](ServiceBench& bench, const char* title, std::vector<Row>& rows) {
    if (!bench.waitForServer()) {
      std::fprintf(stderr, "bench_service: no status from the %s server within 30 s\n", title);
      return false;
    }
    bench.prepareBoats(most_boats);
    std::printf("\n%s\n", title);
    printHeader();
    for (const std::size_t boats : sizes) {
      rows.push_back(bench.run(boats, seconds));
      printRow(rows.back());
    }
    return true;
  };
  {
    ServiceBench bench(settings, pool, covariance, {}, {});
    if (!runFleets(bench, "plain DDS", plain_rows)) return 1;
    if (flood) {
      unloaded = bench.run(flood_boats, seconds);
      memory_before_flood = bench.serverMemoryMib();
      flooded = bench.run(flood_boats, seconds, 1);
      memory_after_flood = bench.serverMemoryMib();
    }
    uploads_sent = bench.uploadsSent();
    upload_bytes = bench.uploadBytes();
  }
  if (secure) {
    const std::filesystem::path pki = makeBenchPki();
    {
      ServiceBench bench(settings, pool, covariance, pki / "identities/shore", pki / "identities/bench");
      const char* title =
          "DDS Security (governance: discovery and liveliness encrypted, payloads encrypted, metadata signed,\n"
          "corrections and tiles with origin authentication)";
      if (!runFleets(bench, title, secure_rows))
        return 1;
    }
    std::filesystem::remove_all(pki);
    std::printf("\nsecure / plain, same run\n%6s %12s %10s %10s\n", "boats", "answered/s", "p50", "p99");
    for (std::size_t i = 0; i < sizes.size(); ++i)
      std::printf("%6zu %12.2f %10.2f %10.2f\n", sizes[i], ratio(secure_rows[i].answered_per_s, plain_rows[i].answered_per_s),
                  ratio(secure_rows[i].p50_ms, plain_rows[i].p50_ms), ratio(secure_rows[i].p99_ms, plain_rows[i].p99_ms));
  }
  if (two_servers) {
    std::vector<double> xs;
    for (const auto& scan : pool) xs.push_back(scan.T_map_sensor.translation().x());
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(xs.size() / 2), xs.end());
    const std::string split = std::to_string(xs[xs.size() / 2]);
    BenchSettings two = settings;
    two.regions = {"-1e7:-1e7:" + split + ":1e7", split + ":-1e7:1e7:1e7"};
    {
      ServiceBench bench(two, pool, covariance, {}, {});
      const std::string title = "two servers (plain DDS), regions x < " + split + " m and x >= " + split + " m, --workers " +
                                std::to_string(std::max<std::size_t>(1, settings.workers / 2)) + " each";
      if (!runFleets(bench, title.c_str(), two_rows)) return 1;
    }
    std::printf("\ntwo servers / one, same run\n%6s %12s %10s %10s %8s\n", "boats", "answered/s", "p50", "p99", "busy");
    for (std::size_t i = 0; i < sizes.size(); ++i)
      std::printf("%6zu %12.2f %10.2f %10.2f %4zu/%-4zu\n", sizes[i], ratio(two_rows[i].answered_per_s, plain_rows[i].answered_per_s),
                  ratio(two_rows[i].p50_ms, plain_rows[i].p50_ms), ratio(two_rows[i].p99_ms, plain_rows[i].p99_ms),
                  two_rows[i].by_status[rivermap_msg_CORRECTION_BUSY], plain_rows[i].by_status[rivermap_msg_CORRECTION_BUSY]);
  }
  if (flood) {
    std::printf("\nflood (plain DDS): %zu boats at %.2f uploads/s, then the same with one more boat at %.0f uploads/s\n",
                flood_boats, settings.upload_hz, 100.0 * settings.upload_hz);
    printHeader();
    printRow(unloaded);
    printRow(flooded);
    std::printf("the others under the flood / unloaded: p50 %.2f, p99 %.2f; the flooding boat: %zu sent, %zu answered, "
                "%zu throttle notices\n",
                ratio(flooded.p50_ms, unloaded.p50_ms), ratio(flooded.p99_ms, unloaded.p99_ms), flooded.flood_sent,
                flooded.flood_answered, flooded.flood_throttle_notices);
    std::printf("server memory: %.0f MiB resident before the flood, %.0f MiB after (peak %.0f MiB)\n",
                memory_before_flood.first, memory_after_flood.first, memory_after_flood.second);
  }
  std::printf("\nbytes per upload %.0f (CDR payload: %zu uploads, plain run); bytes per correction %zu (fixed size, reason <= 160)\n",
              uploads_sent ? static_cast<double>(upload_bytes) / static_cast<double>(uploads_sent) : 0.0, uploads_sent,
              sizeof(rivermap_msg_Correction));
  std::printf("answered/s and latency count relocalizations (busy answers excluded); latency: upload to answer as the\n"
              "boat sees it. The default client uploads every 10 s (0.1 Hz): 50 such boats offer 5 requests/s.\n");
  return 0;
}
