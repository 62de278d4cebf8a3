// The shore server under load: rivermap-server (a separate process, --workers 2 on this 2-core machine) on a
// map, and 1, 10 and 50 simulated boats uploading real sweeps of a pass over loopback DDS, each at
// --upload-hz. Prints, per fleet size, the offered and answered requests per second, the answers by status,
// the latency p50 / p99 from upload to answer as the boat sees it, and the bytes per upload and correction.
// The boats share one DDS participant (the server cannot tell: every sample is keyed by its boat id).
#include <malloc.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "rivermap/relocalization.h"
#include "shared/core/child_process.hpp"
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

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  CLI::App app{"bench_service: relocalizations per second one rivermap-server sustains for 1, 10 and 50 boats, with\n"
               "latency p50 / p99 and the bytes per upload and per correction. Example:\n"
               "  build/bin/bench_service --map out/demo/map_gt --pass out/demo/navigation"};
  std::string map, pass_dir, fleets = "1,10,50";
  double seconds = 20.0, upload_hz = 1.0, prior_sigma_m = 0.5;
  std::size_t scans = 60, workers = 2;
  app.add_option("--map", map, "map folder")->required();
  app.add_option("--pass", pass_dir, "pass whose sweeps (and ground truth, for the priors) the boats upload")->required();
  app.add_option("--fleets", fleets, "comma-separated fleet sizes")->capture_default_str();
  app.add_option("--seconds", seconds, "duration of each fleet size")->capture_default_str();
  app.add_option("--upload-hz", upload_hz, "uploads per second per boat (the default client: 0.1)")->capture_default_str();
  app.add_option("--scans", scans, "distinct sweeps the boats cycle through")->capture_default_str();
  app.add_option("--prior-sigma", prior_sigma_m, "prior sigma and perturbation scale [m] (yaw: 2 deg per 0.5 m)")->capture_default_str();
  app.add_option("--workers", workers, "server worker threads")->capture_default_str();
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

  const std::string tag = "rivermap-bench-service-" + std::to_string(::getpid());
  ::setenv("RIVERMAP_DDS_TAG", tag.c_str(), 1);
  const std::string profile = RIVERMAP_SOURCE_DIR "/deploy/dds/loopback.xml";
  const std::string bin = RIVERMAP_BIN_DIR;
  rivermap::ChildProcess server({bin + "/rivermap-server", map, "--dds-profile", profile, "--workers", std::to_string(workers), "-q"},
                                {{"RIVERMAP_DDS_TAG", tag}});
  rivermap::dds::Participant participant(0, rivermap::dds::loadProfile(profile));
  const dds_entity_t writer = participant.createWriter(rivermap::dds::Topic::kScanUpload);
  const dds_entity_t reader = participant.createReader(rivermap::dds::Topic::kCorrection);
  const dds_entity_t status_reader = participant.createReader(rivermap::dds::Topic::kServerStatus);
  {  // wait for the server
    const auto until = Clock::now() + 30s;
    void* samples[1] = {nullptr};
    dds_sample_info_t info;
    bool up = false;
    while (!up && Clock::now() < until) {
      if (dds_take(status_reader, samples, &info, 1, 1) > 0) {
        up = info.valid_data;
        dds_return_loan(status_reader, samples, 1);
        samples[0] = nullptr;
      }
      std::this_thread::sleep_for(50ms);
    }
    if (!up) {
      std::fprintf(stderr, "bench_service: no server status within 30 s\n");
      return 1;
    }
  }
  std::this_thread::sleep_for(1s);

  std::size_t upload_bytes = 0, uploads_sent = 0;
  std::printf("map %s, pass %s: %zu scans cycled, prior sigma %.2f m / %.1f deg, server --workers %zu\n", map.c_str(),
              pass_dir.c_str(), pool.size(), prior_sigma_m, sigma_yaw * 180.0 / M_PI, workers);
  std::printf("allocator: glibc, M_MMAP_THRESHOLD=256MiB M_TRIM_THRESHOLD=512MiB (bench and server)\n");
  std::printf("%6s %10s %10s %10s %8s %8s %8s %8s %10s %10s\n", "boats", "offered/s", "answered/s", "ok", "degen.", "fail",
              "busy", "lost", "p50 [ms]", "p99 [ms]");
  std::uint32_t request_id = 0;
  std::stringstream list(fleets);
  for (std::string item; std::getline(list, item, ',');) {
    const std::size_t boats = std::stoul(item);
    std::map<std::pair<std::string, std::uint32_t>, Clock::time_point> in_flight;
    std::vector<double> latency_ms;
    std::map<int, std::size_t> by_status;
    std::size_t offered = 0;
    const auto start = Clock::now();
    const auto end = start + std::chrono::duration<double>(seconds);
    const double period_s = 1.0 / upload_hz;
    std::vector<double> next_s(boats);
    for (std::size_t b = 0; b < boats; ++b) next_s[b] = period_s * static_cast<double>(b) / static_cast<double>(boats);
    auto drain = [&] {
      void* samples[32] = {nullptr};
      dds_sample_info_t infos[32];
      for (;;) {
        const int n = dds_take(reader, samples, infos, 32, 32);
        if (n <= 0) return;
        for (int i = 0; i < n; ++i) {
          if (!infos[i].valid_data) continue;
          const auto& c = *static_cast<const rivermap_msg_Correction*>(samples[i]);
          const auto found = in_flight.find({c.boat_id, c.request_id});
          if (found == in_flight.end()) continue;
          if (c.status != rivermap_msg_CORRECTION_BUSY)  // a busy answer is instant and says nothing of matching
            latency_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - found->second).count());
          in_flight.erase(found);
          ++by_status[c.status];
        }
        dds_return_loan(reader, samples, n);
      }
    };
    while (Clock::now() < end) {
      const double now_s = std::chrono::duration<double>(Clock::now() - start).count();
      for (std::size_t b = 0; b < boats; ++b) {
        if (now_s < next_s[b]) continue;
        next_s[b] += period_s;
        const Scan& scan = pool[(request_id + b) % pool.size()];
        rivermap_msg_ScanUpload upload{};
        const std::string boat = "boat-" + std::to_string(b + 1);
        rivermap::dds::copyBounded(upload.boat_id, boat);
        upload.request_id = ++request_id;
        upload.scan_stamp = rivermap::dds::toStamp(scan.stamp_s);
        rivermap::dds::toMessage(scan.T_map_sensor, covariance, upload.prior);
        upload.scale_m = rivermap::dds::kDefaultScanScale_m;
        upload.xyz_q._buffer = const_cast<std::int16_t*>(scan.xyz_q.data());
        upload.xyz_q._length = upload.xyz_q._maximum = static_cast<std::uint32_t>(scan.xyz_q.size());
        in_flight[{boat, upload.request_id}] = Clock::now();
        if (dds_write(writer, &upload) == DDS_RETCODE_OK) {
          ++offered;
          ++uploads_sent;
          upload_bytes += sizeof(rivermap_msg_ScanUpload) - sizeof(upload.xyz_q) + 4 + 2 * scan.xyz_q.size();
        }
      }
      drain();
      std::this_thread::sleep_for(2ms);
    }
    const auto grace = Clock::now() + 5s;  // answers still on their way
    while (!in_flight.empty() && Clock::now() < grace) {
      drain();
      std::this_thread::sleep_for(5ms);
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    std::size_t answered = 0;
    for (const auto& [status, count] : by_status) answered += count;
    std::printf("%6zu %10.1f %10.1f %10zu %8zu %8zu %8zu %8zu %10.1f %10.1f\n", boats, static_cast<double>(offered) / seconds,
                static_cast<double>(answered - by_status[rivermap_msg_CORRECTION_BUSY]) / elapsed,
                by_status[rivermap_msg_CORRECTION_OK], by_status[rivermap_msg_CORRECTION_DEGENERATE],
                by_status[rivermap_msg_CORRECTION_FAILED] + by_status[rivermap_msg_CORRECTION_NO_MAP],
                by_status[rivermap_msg_CORRECTION_BUSY], in_flight.size(), quantile(latency_ms, 0.5), quantile(latency_ms, 0.99));
    std::fflush(stdout);
    std::this_thread::sleep_for(2s);  // let the server's queue empty between fleet sizes
    drain();
  }
  std::printf("bytes per upload %.0f (CDR payload: %zu uploads); bytes per correction %zu (fixed size, reason <= 160)\n",
              uploads_sent ? static_cast<double>(upload_bytes) / static_cast<double>(uploads_sent) : 0.0, uploads_sent,
              sizeof(rivermap_msg_Correction));
  std::printf("answered/s and latency count relocalizations (busy answers excluded); latency: upload to answer as the\n"
              "boat sees it. The default client uploads every 10 s (0.1 Hz): 50 such boats offer 5 requests/s.\n");
  server.signal(SIGTERM);
  return server.wait(15s) == 0 ? 0 : 1;
}
