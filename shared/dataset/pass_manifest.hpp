#pragma once
// The manifest of one pass folder (manifest.json): what was recorded, with which sensors mounted where, in
// which map frame, on which day at which water level. Paths are relative to the pass folder.
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "shared/geo/map_projection.hpp"

namespace rivermap::dataset {

constexpr int kFormatVersion = 1;

struct LidarEntry {
  std::string name;        ///< folder name under lidar/, e.g. "vlp32c"
  std::string model;       ///< "VLP-32C", "VLP-16", "HDL-32E"
  double rate_hz = 10.0;
  Eigen::Isometry3d T_body_sensor = Eigen::Isometry3d::Identity();
  std::string frames_dir;    ///< e.g. "lidar/vlp32c" (frames.csv and one PCD per sweep)
  std::string ground_truth;  ///< TUM of T_map_sensor at the frame stamps; empty for real recordings
  /// The LiDAR kept as the packets it sent instead of PCD sweeps: a pcap capture (frames.csv then names each
  /// sweep by the byte offset of its first record, "@<offset>"), its calibration (ROS velodyne YAML; "" = the
  /// model's nominal one) and its UDP ports. Empty: PCD sweeps.
  std::string capture;
  std::string calibration;
  int data_port = 2368, position_port = 8308;
};

struct GnssEntry {
  double rate_hz = 5.0;
  Eigen::Isometry3d T_body_antenna = Eigen::Isometry3d::Identity();
  std::string log = "gnss/gnss.nmea";
  std::string ground_truth;  ///< TUM of the antenna (body orientation) at the epochs; empty for real data
};

struct PassManifest {
  int format_version = kFormatVersion;
  std::string scenario;   ///< scenario name, or "recorded" for real data
  std::string pass;       ///< "survey", "navigation", ...
  std::string direction;  ///< "upstream" / "downstream" / ""
  std::string start_utc;  ///< ISO 8601
  double start_stamp_s = 0.0, end_stamp_s = 0.0;  ///< UTC seconds since the Unix epoch
  double water_level_m = 0.0;                     ///< map-frame height of the water surface
  geo::ProjectionSpec projection;
  std::vector<LidarEntry> lidars;
  GnssEntry gnss;
  std::string body_ground_truth;  ///< TUM of T_map_body, 100 Hz
  std::string labels;             ///< section labels CSV
  std::string gnss_truth;         ///< per-epoch truth CSV of the simulator
  std::string world;              ///< world description JSON (true surfaces)
  unsigned seed = 0;        ///< the simulator's sampling seed
  unsigned world_seed = 0;  ///< the simulator's world seed (older manifests: the sampling seed)

  const LidarEntry& lidar(const std::string& name) const;  ///< throws InputError naming the sensor
  /// Lever arm from the antenna to a LiDAR, in the body frame [m].
  Eigen::Vector3d leverArmAntennaToLidar_m(const std::string& lidar_name) const;
};

void writeManifest(const std::filesystem::path& path, const PassManifest& manifest);
/// Throws InputError naming the file and the missing or malformed field.
PassManifest readManifest(const std::filesystem::path& path);

}  // namespace rivermap::dataset
