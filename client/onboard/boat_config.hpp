#pragma once
// One boat's configuration file (YAML, docs/live-boat.md): who it is, its sensors and their ports and
// mountings, its GNSS source, the map frame and water level, the shore link, the outputs. Read once at start;
// a mistake is an InputError naming the file and the field, and unknown fields are mistakes.
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "client/onboard/gnss_receiver.hpp"
#include "client/onboard/live_sensor_source.hpp"
#include "client/pipeline/online_localizer.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/geo/map_projection.hpp"

namespace rivermap::onboard {

struct BoatLidar {
  std::string name;                ///< e.g. "vlp32c"
  std::string model = "VLP-32C";   ///< VLP-16, VLP-32C, HDL-32E
  bool odometry = false;           ///< the LiDAR the odometry runs on (exactly one)
  std::string bind_address = "0.0.0.0";
  int data_port = 2368, position_port = 8308;
  std::filesystem::path calibration;  ///< ROS velodyne YAML; empty: the model's nominal table
  Eigen::Isometry3d T_body_sensor = Eigen::Isometry3d::Identity();
};

struct NmeaOutputSettings {
  std::string udp;                  ///< "HOST:PORT" to send GGA, RMC, HDT to; empty: none
  std::filesystem::path serial;     ///< a serial port to write them to; empty: none
  int baud = 4800;                  ///< NMEA 0183's own rate
  std::string talker = "GN";
};

struct BoatConfig {
  std::string boat_id = "boat-1";
  geo::ProjectionSpec projection;   ///< the map frame (as the map's map.json has it)
  double water_level_m = 0.0;       ///< map z of the water surface
  std::vector<BoatLidar> lidars;
  Eigen::Isometry3d T_body_antenna = Eigen::Isometry3d::Identity();
  LiveGnssSettings gnss;
  std::filesystem::path dds_profile;
  int dds_domain = 0;
  std::size_t upload_every = 100;
  std::filesystem::path tile_cache;  ///< empty: no tiles fetched
  double tile_radius_m = 150.0;
  NmeaOutputSettings nmea_output;
  std::filesystem::path recording_folder;  ///< empty: nothing recorded
  double recording_budget_gb = 20.0;
  double recording_rotate_s = 300.0;
  std::filesystem::path trajectory_log;     ///< TUM of the boat (and its .sweeps.csv, .corrections.csv); empty: none

  const BoatLidar& odometryLidar() const;
};

BoatConfig readBoatConfig(const std::filesystem::path& path);
void writeBoatConfig(const std::filesystem::path& path, const BoatConfig& config);

/// The boat a recorded pass was made by (its mountings, map frame, water level, its LiDARs on their capture
/// ports moved by `port_offset`; `odometry_lidar` takes the odometry role), with GNSS from gpsd: a
/// configuration that a live client fed the same pass by rivermap-replay runs as that boat.
BoatConfig boatConfigOf(const dataset::PassDataset& pass, const std::string& odometry_lidar, int port_offset = 0);

/// The live sensors of `config` (calibrations read: InputError naming the file).
LiveSettings liveSettingsOf(const BoatConfig& config);
pipeline::BoatSetup boatSetupOf(const BoatConfig& config);

}  // namespace rivermap::onboard
