#include "shared/sim/pass_generator.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <thread>

#include "shared/core/input_error.hpp"
#include "shared/dataset/frame_index.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/section_labels_csv.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_writer.hpp"
#include "shared/sim/boat_motion.hpp"
#include "shared/sim/gnss_model.hpp"
#include "shared/sim/mounting_error.hpp"
#include "shared/sim/seeds.hpp"
#include "shared/sim/lidar_model.hpp"
#include "shared/sim/ray_caster.hpp"
#include "shared/sim/section_labeler.hpp"
#include "shared/sim/simulated_capture.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"

namespace rivermap::sim {

namespace {

// A capture's ports: each LiDAR of the boat on its own pair, as installations configure them; the first on the
// Velodyne defaults, the next two ports up each.
constexpr int kFirstDataPort = 2368, kFirstPositionPort = 8308;

std::string frameFileName(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06zu.pcd", index);
  return name;
}

void report(const GenerateOptions& options, const std::string& stage, double fraction) {
  if (options.progress) options.progress(stage, fraction);
}

struct RenderedLidar {
  std::vector<dataset::FrameEntry> frames;
  LidarSummary summary;
};

RenderedLidar renderLidar(const LidarModel& model, const BoatTrajectory& boat, const std::vector<double>& stamps,
                          const std::filesystem::path& dir, std::uint64_t seed, const GenerateOptions& options) {
  RenderedLidar out;
  out.frames.resize(stamps.size());
  std::atomic<std::size_t> done{0}, rays{0};
  std::atomic<long long> render_ns{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const int threads = std::max(1, options.threads);
  auto worker = [&](int id) {
    io::LidarCloud cloud;  // reused across sweeps: no per-frame allocation once it has grown
    cloud.reserve(model.raysPerSweep());
    try {
      for (std::size_t i = static_cast<std::size_t>(id); i < stamps.size(); i += static_cast<std::size_t>(threads)) {
        const auto start = std::chrono::steady_clock::now();
        const ScanCounts counts = model.scan(boat, stamps[i], mixSeed(seed, i), cloud);
        render_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
        rays += counts.rays;
        io::writeLidarPcd(dir / frameFileName(i), cloud);
        out.frames[i] = {i, stamps[i], frameFileName(i), cloud.size()};
        ++done;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
  while (done < stamps.size()) {  // a failing worker stops early; the others finish their share
    report(options, "lidar " + model.config().name,
           static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, stamps.size())));
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    std::lock_guard<std::mutex> lock(failure_mutex);
    if (failure) break;
  }
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  report(options, "lidar " + model.config().name, 1.0);
  double points = 0.0;
  for (const auto& f : out.frames) points += static_cast<double>(f.points);
  out.summary.frames = stamps.size();
  out.summary.mean_points = stamps.empty() ? 0.0 : points / static_cast<double>(stamps.size());
  out.summary.render_seconds = static_cast<double>(render_ns.load()) * 1e-9;
  out.summary.rays = rays;
  return out;
}

// Capture: sweeps rendered in parallel a chunk at a time, then packed into packets in time order. The sensor
// echoes the receiver's $GPRMC of each whole second in its position packets.
RenderedLidar renderCapture(const LidarModel& model, const BoatTrajectory& boat, const std::vector<double>& stamps,
                            const std::filesystem::path& pcap, const dataset::LidarEntry& entry,
                            const std::vector<nmea::GnssFix>& fixes, std::uint64_t seed, const GenerateOptions& options) {
  RenderedLidar out;
  out.frames.resize(stamps.size());
  velodyne::UdpEndpoints data, position;
  data.source_port = data.destination_port = static_cast<std::uint16_t>(entry.data_port);
  position.source_port = position.destination_port = static_cast<std::uint16_t>(entry.position_port);
  SimulatedCapture capture(pcap, model.config(), model.stepsPerSweep(), data, position);
  const int threads = std::max(1, options.threads);
  const std::size_t chunk = static_cast<std::size_t>(threads) * 4;
  std::vector<SweepFirings> firings(chunk);
  std::vector<ScanCounts> counts(chunk);
  std::size_t next_fix = 0;
  std::atomic<long long> render_ns{0};
  for (std::size_t first = 0; first < stamps.size(); first += chunk) {
    const std::size_t n = std::min(chunk, stamps.size() - first);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (std::size_t j = static_cast<std::size_t>(t); j < n; j += static_cast<std::size_t>(threads)) {
          const auto start = std::chrono::steady_clock::now();
          counts[j] = model.scanFirings(boat, stamps[first + j], mixSeed(seed, first + j), firings[j]);
          render_ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
        }
      });
    for (auto& th : pool) th.join();
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = first + j;
      for (; next_fix < fixes.size() && fixes[next_fix].stamp_s <= stamps[i]; ++next_fix)
        if (std::abs(fixes[next_fix].stamp_s - std::round(fixes[next_fix].stamp_s)) < 1e-6) {
          nmea::GnssFix rmc = fixes[next_fix];
          rmc.talker = "GP";  // a Velodyne expects $GPRMC
          capture.setRmc(nmea::formatRmc(rmc));
        }
      out.frames[i] = {i, stamps[i], "@" + std::to_string(capture.addSweep(stamps[i], firings[j])), counts[j].returns};
      out.summary.rays += counts[j].rays;
    }
    report(options, "lidar " + model.config().name, static_cast<double>(first + n) / static_cast<double>(stamps.size()));
  }
  capture.commit();
  double points = 0.0;
  for (const auto& f : out.frames) points += static_cast<double>(f.points);
  out.summary.frames = stamps.size();
  out.summary.mean_points = stamps.empty() ? 0.0 : points / static_cast<double>(stamps.size());
  out.summary.render_seconds = static_cast<double>(render_ns.load()) * 1e-9;
  return out;
}

void writeNmeaLog(const std::filesystem::path& path, const std::vector<nmea::GnssFix>& fixes) {
  io::AtomicFile file(path);
  for (const auto& fix : fixes)
    file.stream() << nmea::formatGga(fix) << "\r\n" << nmea::formatRmc(fix) << "\r\n" << nmea::formatGst(fix) << "\r\n";
  file.commit();
}

void writeGnssTruth(const std::filesystem::path& path, const std::vector<GnssEpochTruth>& truth) {
  io::AtomicFile file(path);
  file.stream() << "stamp_s,kind,visible_satellites,deck_overhead,wrong_fix,error_x_m,error_y_m,error_z_m\n";
  char line[192];
  for (const auto& e : truth) {
    std::snprintf(line, sizeof(line), "%.3f,%s,%d,%d,%d,%.4f,%.4f,%.4f\n", e.stamp_s, nmea::toString(e.kind).data(),
                  e.visible_satellites, e.deck_overhead ? 1 : 0, e.wrong_fix ? 1 : 0, e.error_m.x(), e.error_m.y(),
                  e.error_m.z());
    file.stream() << line;
  }
  file.commit();
}

Trajectory sampleTrajectory(const BoatTrajectory& boat, const std::vector<double>& stamps, const Eigen::Isometry3d& T_body_frame) {
  Trajectory out;
  out.reserve(stamps.size());
  for (double t : stamps) out.push_back({t, boat.T_map_body(t) * T_body_frame});
  return out;
}

// first + i * period, not repeated addition: stamps stay on the grid over long passes.
std::vector<double> regularStamps(double first, double last, double period) {
  std::vector<double> stamps;
  for (std::size_t i = 0; first + static_cast<double>(i) * period <= last + 1e-9; ++i)
    stamps.push_back(first + static_cast<double>(i) * period);
  return stamps;
}

}  // namespace

double parseUtc(const std::string& iso, const std::string& where) {
  std::tm tm{};
  double seconds = 0.0;
  int consumed = 0;
  if (std::sscanf(iso.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%n", &tm.tm_year, &tm.tm_mon, &tm.tm_mday, &tm.tm_hour,
                  &tm.tm_min, &seconds, &consumed) != 6 || iso.substr(static_cast<size_t>(consumed)) != "Z")
    throw InputError(where + ": '" + iso + "' is not a UTC time like 2023-05-12T03:00:00Z");
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  return static_cast<double>(timegm(&tm)) + seconds;
}

PassSummary generatePass(const ScenarioConfig& scenario, const World& world, std::size_t pass_index,
                         const std::filesystem::path& scenario_folder, const GenerateOptions& options) {
  const PassConfig& pass = scenario.passes.at(pass_index);
  const std::filesystem::path final_dir = scenario_folder / pass.name;
  const std::filesystem::path dir = scenario_folder / (pass.name + ".partial-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  try {
    const unsigned pass_seed = static_cast<unsigned>(mixSeed(scenario.seed, pass_index + 1));
    report(options, "route", 0.0);
    const Route route = buildRoute(world, pass);
    const double start = parseUtc(pass.start_utc, "pass '" + pass.name + "' start_utc");
    BoatTrajectory boat = BoatTrajectory::generate(route, pass, start, pass_seed);
    const double end = options.max_duration_s > 0.0 ? std::min(boat.endStamp(), start + options.max_duration_s) : boat.endStamp();

    const RayCaster caster(world.boxes, static_cast<int>(pass_index));
    const MovingVessels vessels(world, pass.vessels, boat.startStamp(), pass.water_level_m);
    const geo::MapProjection projection(scenario.projection);
    GnssModel gnss(scenario.gnss, caster, projection, pass_seed + 1u);
    std::vector<nmea::GnssFix> fixes;
    std::vector<GnssEpochTruth> gnss_truth;
    report(options, "gnss", 0.0);
    gnss.run(boat, fixes, gnss_truth);
    while (!gnss_truth.empty() && gnss_truth.back().stamp_s > end) gnss_truth.pop_back(), fixes.pop_back();

    dataset::PassManifest manifest;
    manifest.scenario = scenario.name;
    manifest.pass = pass.name;
    manifest.direction = pass.direction;
    manifest.start_utc = pass.start_utc;
    manifest.start_stamp_s = start;
    manifest.end_stamp_s = end;
    manifest.water_level_m = pass.water_level_m;
    manifest.projection = scenario.projection;
    manifest.seed = scenario.seed;
    manifest.world_seed = scenario.worldSeed();
    manifest.world = "../world.json";
    manifest.gnss.rate_hz = scenario.gnss.rate_hz;
    manifest.gnss.T_body_antenna = scenario.gnss.T_body_antenna.transform();
    manifest.gnss.log = "gnss/gnss.nmea";
    manifest.gnss.ground_truth = "ground_truth/T_map_antenna.tum";
    manifest.body_ground_truth = "ground_truth/T_map_body.tum";
    manifest.labels = "labels.csv";
    manifest.gnss_truth = "ground_truth/gnss_epochs.csv";

    writeNmeaLog(dir / manifest.gnss.log, fixes);
    writeGnssTruth(dir / manifest.gnss_truth, gnss_truth);
    std::vector<double> epoch_stamps;
    for (const auto& e : gnss_truth) epoch_stamps.push_back(e.stamp_s);
    Trajectory antenna = sampleTrajectory(boat, epoch_stamps, Eigen::Isometry3d::Identity());
    for (size_t i = 0; i < antenna.size(); ++i) antenna[i].T_map_frame.translation() = gnss_truth[i].p_map_antenna;
    io::writeTum(dir / manifest.gnss.ground_truth, antenna);
    io::writeTum(dir / manifest.body_ground_truth,
                 sampleTrajectory(boat, regularStamps(start, end, 0.01), Eigen::Isometry3d::Identity()));

    PassSummary summary;
    summary.pass = pass.name;
    summary.folder = final_dir;
    summary.duration_s = end - start;
    summary.distance_m = boat.travelled_m(end);
    std::vector<double> label_stamps;
    for (const auto& lidar : scenario.lidars) {
      if (!lidar.enabled) continue;
      const double period = 1.0 / lidar.rate_hz;
      const std::vector<double> stamps = regularStamps(start, end - period, period);
      if (label_stamps.empty()) label_stamps = stamps;
      dataset::LidarEntry entry;
      entry.name = lidar.name;
      entry.model = lidar.model;
      entry.rate_hz = lidar.rate_hz;
      // The manifest holds the mount as configured; the sensor fires, and its ground truth is, from the true one.
      entry.T_body_sensor = lidar.T_body_sensor.transform();
      const Eigen::Isometry3d T_body_sensor_true = trueMounting(lidar, scenario.seed);
      entry.frames_dir = "lidar/" + lidar.name;
      entry.ground_truth = "ground_truth/T_map_" + lidar.name + ".tum";
      io::writeTum(dir / entry.ground_truth, sampleTrajectory(boat, stamps, T_body_sensor_true));
      std::filesystem::create_directories(dir / entry.frames_dir);
      if (options.write_lidar && options.lidar_format == LidarFormat::kCapture) {
        entry.capture = entry.frames_dir + "/capture.pcap";
        entry.calibration = entry.frames_dir + "/calibration.yaml";
        entry.data_port = kFirstDataPort + 2 * static_cast<int>(manifest.lidars.size());
        entry.position_port = kFirstPositionPort + 2 * static_cast<int>(manifest.lidars.size());
        velodyne::writeVelodyneCalibration(dir / entry.calibration,
                                           velodyne::nominalCalibration(*velodyne::parseVelodyneModel(lidar.model)));
      }
      if (options.write_lidar) {
        const WaterSurface water{pass.water_level_m, pass.water_wave_height_m, pass.water_returns};
        LidarModel model(lidar, caster, water, T_body_sensor_true);
        model.setVessels(&vessels);
        const std::uint64_t lidar_seed = mixSeed(pass_seed, stableHash(lidar.name));
        RenderedLidar rendered = options.lidar_format == LidarFormat::kCapture
                                     ? renderCapture(model, boat, stamps, dir / entry.capture, entry, fixes, lidar_seed, options)
                                     : renderLidar(model, boat, stamps, dir / entry.frames_dir, lidar_seed, options);
        dataset::writeFrameIndex(dir / entry.frames_dir / "frames.csv", rendered.frames);
        summary.lidars[lidar.name] = rendered.summary;
      } else {
        dataset::writeFrameIndex(dir / entry.frames_dir / "frames.csv", {});
        summary.lidars[lidar.name] = {};
      }
      manifest.lidars.push_back(entry);
    }
    if (label_stamps.empty()) label_stamps = regularStamps(start, end, 0.1);
    const std::vector<SectionLabel> labels =
        labelSections(world, boat, gnss, manifest.gnss.T_body_antenna, label_stamps);
    io::writeSectionLabels(dir / manifest.labels, labels);
    dataset::writeManifest(dir / "manifest.json", manifest);

    for (const auto& e : gnss_truth) ++summary.gnss_epochs[std::string(nmea::toString(e.kind))];
    for (const auto& e : gnss_truth) summary.wrong_fix_epochs += e.wrong_fix ? 1 : 0;
    for (const char* kind : {"open_sky", "short_cover", "long_cover", "monotonous_wall"}) summary.section_length_m[kind] = 0.0;
    for (size_t i = 0; i + 1 < labels.size(); ++i) {
      const double step = boat.travelled_m(labels[i + 1].stamp_s) - boat.travelled_m(labels[i].stamp_s);
      summary.section_length_m[std::string(toString(labels[i].cover))] += step;
      if (labels[i].monotonous_wall) summary.section_length_m["monotonous_wall"] += step;
    }
    std::filesystem::remove_all(final_dir);
    std::filesystem::rename(dir, final_dir);
    return summary;
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
    throw;
  }
}

}  // namespace rivermap::sim
