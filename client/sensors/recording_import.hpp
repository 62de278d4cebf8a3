#pragma once
// A recording (one Velodyne capture per LiDAR, a GNSS log) to a pass folder of docs/dataset-format.md, which
// PassDataset::open reads: lidar/<name>/frames.csv with one PCD per sweep, gnss/gnss.nmea, and a manifest with
// "scenario": "recorded" and empty ground-truth paths. The folder is written as <output>.partial-<pid> and
// renamed to <output> at the end, so an interrupted import leaves no half-written pass under the final name.
// Time: see velodyne_capture.hpp (LiDAR) and docs/sensors.md; the GNSS log's stamps are its own (RMC dates).
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "shared/velodyne/velodyne_capture.hpp"
#include "shared/geo/map_projection.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::sensors {

using velodyne::CaptureResult;
using velodyne::CaptureSurvey;
using velodyne::DecoderSettings;
using velodyne::LidarClock;
using velodyne::VelodyneModel;
using velodyne::VelodynePorts;

struct LidarRecording {
  std::string name;  ///< folder name under lidar/: letters, digits, '_' and '-'
  VelodyneModel model = VelodyneModel::kVlp16;
  std::filesystem::path capture;                     ///< pcap / pcapng
  std::optional<std::filesystem::path> calibration;  ///< ROS YAML; the model's nominal table when absent
  Eigen::Isometry3d T_body_sensor = Eigen::Isometry3d::Identity();
};

struct ImportSettings {
  std::vector<LidarRecording> lidars;
  std::optional<std::filesystem::path> gnss_log;  ///< NMEA 0183; else the position packets' sentences
  std::filesystem::path output;                   ///< the pass folder; its name is the pass name
  LidarClock clock = LidarClock::kAuto;
  DecoderSettings decoder;
  VelodynePorts ports;
  Eigen::Isometry3d T_body_antenna = Eigen::Isometry3d::Identity();
  double water_level_m = 0.0;
  std::optional<geo::ProjectionSpec> projection;  ///< default: local ENU at the first fix with a position
  std::string direction;
};

struct LidarImportSummary {
  std::string name;
  VelodyneModel model = VelodyneModel::kVlp16;
  bool nominal_calibration = false;
  LidarClock clock = LidarClock::kHost;
  std::string clock_reason;  ///< why this clock and which hour reference
  CaptureSurvey survey;
  CaptureResult capture;
  std::size_t frames = 0, points = 0, skipped_sweeps = 0;
  double rate_hz = 0.0;
};

struct ImportSummary {
  std::vector<LidarImportSummary> lidars;
  std::string gnss_source;  ///< the log's path, "position packets" or "none"
  std::vector<nmea::GnssFix> gnss_fixes;
  nmea::NmeaStats gnss_stats;
  double start_stamp_s = 0.0, end_stamp_s = 0.0;
  double overlap_s = 0.0;  ///< time during which both LiDAR and GNSS data exist
  std::vector<std::string> warnings;
  std::filesystem::path folder;
};

/// Called as a LiDAR's packets are decoded: (lidar name, packets done, packets in its capture).
using ImportProgress = std::function<void(const std::string& lidar, std::size_t done, std::size_t total)>;

/// Throws InputError naming the input (capture, calibration, log, LiDAR name) for bad input; the partial folder
/// is removed then.
ImportSummary importRecording(const ImportSettings& settings, const ImportProgress& progress = {});

/// ISO 8601 UTC with milliseconds, "2018-05-03T11:40:06.362Z".
std::string isoUtc(double stamp_s);

}  // namespace rivermap::sensors
