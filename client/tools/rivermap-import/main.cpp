// rivermap-import: turns a recording (one Velodyne pcap per LiDAR, a GNSS NMEA log) into a pass folder that
// every rivermap tool reads. Progress goes to stderr, the summary to stdout; bad input exits 1 with a message.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "client/sensors/recording_import.hpp"
#include "shared/core/input_error.hpp"

namespace {

using namespace rivermap;
using namespace rivermap::sensors;
using namespace rivermap::velodyne;

constexpr const char* kDescription = R"(rivermap-import: a real recording -> a rivermap pass folder.

Reads one Velodyne capture (pcap/pcapng, Ethernet/IPv4/UDP: data packets to port 2368, position packets to
port 8308) per LiDAR and a GNSS NMEA 0183 log, decodes full sweeps (VLP-16, VLP-32C, HDL-32E; strongest,
last and dual returns, per-laser ROS calibration YAML) and writes OUT/ with manifest.json, lidar/NAME/
frames.csv + one PCD per sweep (x y z intensity ring t, sensor frame x forward y left z up, t = s since the
sweep's first firing) and gnss/gnss.nmea, as docs/dataset-format.md describes. Ground-truth paths are empty.

Time: Velodyne stamps are microseconds past the hour. With --lidar-clock auto (default) the sensor clock is
taken as UTC when its position packets say PPS locked; the hour then comes from their $GPRMC, else from the
capture time (moved into the GNSS log's span if it lies outside). Otherwise the sensor clock is free-running
and only measures time between packets; the absolute time is the capture time of the first packet (host
clock). Without --gnss, the position packets' NMEA becomes the GNSS log.

Example:
  rivermap-import --lidar vlp16=VLP-16:vlp16.pcap:VLP16db.yaml --gnss receiver.nmea \
      --mount vlp16=0.6,0,1.6,0,0.3826834,0,0.9238795 --mount antenna=-0.8,0.3,2.4 -o out/recorded/survey
)";

std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    try {
      size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number");
    }
  }
  return values;
}

// "x,y,z" or "x,y,z,qx,qy,qz,qw" (metres; Hamilton quaternion) as T_body_frame.
Eigen::Isometry3d mounting(const std::string& text, const std::string& what) {
  const auto v = numbers(text, what);
  if (v.size() != 3 && v.size() != 7) throw InputError(what + ": give x,y,z or x,y,z,qx,qy,qz,qw");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  if (v.size() == 7) {
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
    if (std::abs(q.norm() - 1.0) > 1e-6) throw InputError(what + ": the quaternion is not unit");
    T.linear() = q.toRotationMatrix();
  }
  return T;
}

bool isYaml(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  return ext == ".yaml" || ext == ".yml";
}

// NAME=MODEL:CAPTURE[:CALIB.yaml]
LidarRecording lidarSpec(const std::string& text) {
  const std::string what = "--lidar " + text;
  const auto equals = text.find('=');
  const auto colon = text.find(':', equals == std::string::npos ? 0 : equals);
  if (equals == std::string::npos || colon == std::string::npos)
    throw InputError(what + ": expected NAME=MODEL:CAPTURE.pcap[:CALIB.yaml]");
  LidarRecording lidar;
  lidar.name = text.substr(0, equals);
  const std::string model = text.substr(equals + 1, colon - equals - 1);
  const auto parsed = parseVelodyneModel(model);
  if (!parsed) throw InputError(what + ": model '" + model + "' is not VLP-16, VLP-32C or HDL-32E");
  lidar.model = *parsed;
  std::string rest = text.substr(colon + 1);
  const auto last = rest.rfind(':');
  if (last != std::string::npos && isYaml(rest.substr(last + 1))) {
    lidar.calibration = rest.substr(last + 1);
    rest = rest.substr(0, last);
  }
  lidar.capture = rest;
  return lidar;
}

void printProgress(const std::string& lidar, std::size_t done, std::size_t total) {
  std::fprintf(stderr, "\r%s: %3.0f %% (%zu / %zu packets)%s", lidar.c_str(),
               total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0, done, total,
               done >= total ? "\n" : "");
}

void printSummary(const ImportSummary& summary) {
  std::cout << "rivermap-import: wrote " << summary.folder.string() << "\n";
  for (const auto& lidar : summary.lidars) {
    const auto& d = lidar.capture.decoder;
    const auto& src = lidar.capture.source;
    const auto& pcap = lidar.capture.pcap;
    std::cout << "  " << lidar.name << " (" << toString(lidar.model) << ", "
              << (lidar.nominal_calibration ? "nominal calibration" : "calibration file") << "): " << lidar.frames
              << " frames, " << lidar.points << " points, " << lidar.rate_hz << " Hz; " << lidar.clock_reason << "\n"
              << "    packets: " << src.data_packets << " data, " << src.position_packets << " position; skipped "
              << src.wrong_size << " wrong size, " << src.other_traffic << " other UDP, " << pcap.not_udp
              << " not UDP, " << pcap.truncated_records << " truncated, " << d.bad_block_flag << " bad blocks, "
              << d.unknown_return_mode << " unknown return mode\n";
  }
  std::map<std::string, size_t> kinds;
  for (const auto& fix : summary.gnss_fixes) ++kinds[std::string(toString(fix.kind))];
  std::cout << "  GNSS (" << summary.gnss_source << "): " << summary.gnss_fixes.size() << " epochs";
  for (const auto& [kind, count] : kinds) std::cout << ", " << kind << " " << count;
  std::cout << "; skipped " << summary.gnss_stats.bad_checksum << " bad checksum, " << summary.gnss_stats.malformed
            << " malformed\n";
  std::cout << "  time: " << isoUtc(summary.start_stamp_s) << " .. " << isoUtc(summary.end_stamp_s)
            << ", LiDAR/GNSS overlap " << summary.overlap_s << " s\n";
  for (const auto& warning : summary.warnings) std::cout << "  warning: " << warning << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(kDescription, "rivermap-import");
  std::vector<std::string> lidar_specs, mounts;
  std::string gnss, out, clock = "auto", azimuth = "per-laser", dual = "both", projection = "local_enu";
  ImportSettings settings;
  bool quiet = false;
  app.add_option("--lidar", lidar_specs, "NAME=MODEL:CAPTURE.pcap[:CALIB.yaml], once per LiDAR; MODEL is VLP-16, "
                                         "VLP-32C or HDL-32E; without CALIB the manual's nominal angles")->required();
  app.add_option("--gnss", gnss, "GNSS log, NMEA 0183 (copied as gnss/gnss.nmea); default: the position packets' NMEA")
      ->check(CLI::ExistingFile);
  app.add_option("-o,--out", out, "pass folder to write (its name is the pass name); replaced if it exists")->required();
  app.add_option("--mount", mounts, "NAME=x,y,z[,qx,qy,qz,qw]: T_body_NAME for a LiDAR or 'antenna' [m]; default identity");
  app.add_option("--lidar-clock", clock, "auto | gnss (PPS-synchronised: us past the UTC hour) | host (free-running)")
      ->check(CLI::IsMember({"auto", "gnss", "host"}));
  app.add_option("--azimuth", azimuth,
                 "per-laser (each return at its firing time) | per-sequence (as PCL's grabbers) | pcl (also cut to "
                 "0.01 deg as they do, for comparisons)")
      ->check(CLI::IsMember({"per-laser", "per-sequence", "pcl"}));
  app.add_option("--dual", dual, "dual return mode: both | last | strongest")->check(CLI::IsMember({"both", "last", "strongest"}));
  app.add_option("--min-range", settings.decoder.min_range_m, "drop returns closer than this [m]");
  app.add_option("--max-range", settings.decoder.max_range_m, "drop returns farther than this [m]");
  app.add_option("--projection", projection, "map frame at the first GNSS fix: local_enu | utm:ZONE | jprcs:ZONE");
  app.add_option("--water-level", settings.water_level_m, "water surface height in the map frame [m]");
  app.add_option("--direction", settings.direction, "upstream | downstream (not interpreted)");
  app.add_option("--data-port", settings.ports.data, "UDP port of the data packets");
  app.add_option("--position-port", settings.ports.position, "UDP port of the position packets");
  app.add_flag("-q,--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);

  try {
    for (const auto& spec : lidar_specs) settings.lidars.push_back(lidarSpec(spec));
    for (const auto& mount : mounts) {
      const auto equals = mount.find('=');
      if (equals == std::string::npos) throw InputError("--mount " + mount + ": expected NAME=x,y,z[,qx,qy,qz,qw]");
      const std::string name = mount.substr(0, equals);
      const Eigen::Isometry3d T = mounting(mount.substr(equals + 1), "--mount " + mount);
      if (name == "antenna") {
        settings.T_body_antenna = T;
        continue;
      }
      bool found = false;
      for (auto& lidar : settings.lidars)
        if (lidar.name == name) lidar.T_body_sensor = T, found = true;
      if (!found) throw InputError("--mount " + mount + ": no LiDAR named '" + name + "'");
    }
    if (!gnss.empty()) settings.gnss_log = gnss;
    settings.output = out;
    settings.clock = *parseLidarClock(clock);
    settings.decoder.azimuth = azimuth == "per-laser"      ? AzimuthModel::kPerLaserTiming
                               : azimuth == "per-sequence" ? AzimuthModel::kPerFiringSequence
                                                           : AzimuthModel::kPclCompatible;
    settings.decoder.dual = dual == "both" ? DualReturns::kBoth : dual == "last" ? DualReturns::kLast : DualReturns::kStrongest;
    if (projection != "local_enu") {
      const auto colon = projection.find(':');
      const auto kind = geo::parseProjectionKind(projection.substr(0, colon));
      if (!kind || colon == std::string::npos) throw InputError("--projection " + projection + ": use local_enu, utm:ZONE or jprcs:ZONE");
      geo::ProjectionSpec spec;
      spec.kind = *kind;
      spec.zone = static_cast<int>(numbers(projection.substr(colon + 1), "--projection").at(0));
      settings.projection = spec;  // origin: set from the first fix below
    }
    ImportProgress progress;
    if (!quiet) progress = printProgress;
    if (settings.projection) {
      // The origin of a projected frame is still the first fix, so that float32 clouds keep small coordinates.
      ImportSettings probe = settings;
      probe.projection.reset();
      const auto fixes = settings.gnss_log ? nmea::readNmeaLog(*settings.gnss_log) : std::vector<nmea::GnssFix>{};
      for (const auto& fix : fixes)
        if (fix.hasPosition()) {
          settings.projection->origin = {fix.latitude_deg, fix.longitude_deg,
                                         std::isfinite(fix.altitudeEllipsoidal_m()) ? fix.altitudeEllipsoidal_m() : 0.0};
          settings.projection->geoid_separation_m = std::isfinite(fix.geoid_separation_m) ? fix.geoid_separation_m : 0.0;
          break;
        }
      geo::MapProjection check(*settings.projection);  // a wrong zone fails here, before any work
    }
    printSummary(importRecording(settings, progress));
  } catch (const InputError& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
