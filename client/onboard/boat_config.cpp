#include "client/onboard/boat_config.hpp"

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <set>

#include "shared/core/input_error.hpp"
#include "shared/geo/projection_json.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"

namespace rivermap::onboard {

namespace {

// A YAML map with its allowed keys; reading a key checks its type and names the field on a mistake.
class Section {
 public:
  Section(const YAML::Node& node, std::string where, std::set<std::string> allowed) : node_(node), where_(std::move(where)) {
    if (!node.IsMap()) throw InputError(where_ + ": expected a map");
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      if (!allowed.count(key)) throw InputError(where_ + ": unknown field '" + key + "'");
    }
  }
  std::string at(const std::string& key) const { return where_ + "." + key; }
  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  const YAML::Node& node() const { return node_; }
  template <typename T>
  void get(const std::string& key, T& out) const {
    if (!has(key)) return;
    try {
      out = node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(at(key) + ": '" + YAML::Dump(node_[key]) + "' has the wrong type");
    }
  }
  Section child(const std::string& key, std::set<std::string> allowed) const { return Section(node_[key], at(key), std::move(allowed)); }

 private:
  YAML::Node node_;
  std::string where_;
};

nlohmann::json toJson(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& item : node) out[item.first.as<std::string>()] = toJson(item.second);
    return out;
  }
  if (node.IsSequence()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& item : node) out.push_back(toJson(item));
    return out;
  }
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return node.as<std::string>();
  }
}

Eigen::Isometry3d readMounting(const Section& parent, const std::string& key) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!parent.has(key)) return T;
  const Section m = parent.child(key, {"translation_m", "rotation_xyzw"});
  std::vector<double> t{0, 0, 0}, q{0, 0, 0, 1};
  m.get("translation_m", t);
  m.get("rotation_xyzw", q);
  if (t.size() != 3) throw InputError(m.at("translation_m") + ": needs 3 numbers");
  if (q.size() != 4 || std::abs(Eigen::Vector4d(q[0], q[1], q[2], q[3]).norm() - 1.0) > 1e-6)
    throw InputError(m.at("rotation_xyzw") + ": needs a unit quaternion x, y, z, w");
  T.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

void requirePort(int port, const std::string& where) {
  if (port <= 0 || port > 65535) throw InputError(where + ": " + std::to_string(port) + " is not a UDP port");
}

BoatLidar readLidar(const Section& s) {
  BoatLidar l;
  s.get("name", l.name);
  s.get("model", l.model);
  std::string role = "other";
  s.get("role", role);
  if (role != "odometry" && role != "other") throw InputError(s.at("role") + ": '" + role + "' is not odometry or other");
  l.odometry = role == "odometry";
  s.get("bind_address", l.bind_address);
  s.get("data_port", l.data_port);
  s.get("position_port", l.position_port);
  std::string calibration;
  s.get("calibration", calibration);
  l.calibration = calibration;
  l.T_body_sensor = readMounting(s, "mounting");
  if (l.name.empty()) throw InputError(s.at("name") + ": required");
  if (!velodyne::parseVelodyneModel(l.model)) throw InputError(s.at("model") + ": '" + l.model + "' is not VLP-16, VLP-32C or HDL-32E");
  requirePort(l.data_port, s.at("data_port"));
  requirePort(l.position_port, s.at("position_port"));
  return l;
}

void readGnss(const Section& s, BoatConfig& c) {
  std::string source = "gpsd";
  s.get("source", source);
  if (source == "gpsd") c.gnss.kind = LiveGnssSettings::Kind::kGpsd;
  else if (source == "serial") c.gnss.kind = LiveGnssSettings::Kind::kSerial;
  else if (source == "none") c.gnss.kind = LiveGnssSettings::Kind::kNone;
  else throw InputError(s.at("source") + ": '" + source + "' is not gpsd, serial or none");
  s.get("gpsd_host", c.gnss.gpsd.host);
  s.get("gpsd_port", c.gnss.gpsd.port);
  std::string device;
  s.get("device", device);
  c.gnss.serial.device = device;
  s.get("baud", c.gnss.serial.baud);
  s.get("epoch_quiet_s", c.gnss.epoch_quiet_s);
  c.T_body_antenna = readMounting(s, "antenna");
  if (c.gnss.kind == LiveGnssSettings::Kind::kSerial && device.empty()) throw InputError(s.at("device") + ": required for a serial source");
}

void readOutputs(const Section& s, BoatConfig& c) {
  std::string serial;
  s.get("nmea_udp", c.nmea_output.udp);
  s.get("nmea_serial", serial);
  c.nmea_output.serial = serial;
  s.get("nmea_baud", c.nmea_output.baud);
  s.get("nmea_talker", c.nmea_output.talker);
  if (c.nmea_output.talker.size() != 2) throw InputError(s.at("nmea_talker") + ": two letters, e.g. GN");
}

void readShore(const Section& s, BoatConfig& c) {
  std::string tiles, profile;
  s.get("dds_profile", profile);
  s.get("dds_domain", c.dds_domain);
  s.get("upload_every", c.upload_every);
  s.get("tile_cache", tiles);
  s.get("tile_radius_m", c.tile_radius_m);
  c.dds_profile = profile, c.tile_cache = tiles;
  if (c.upload_every == 0) throw InputError(s.at("upload_every") + ": must be at least 1");
}

void readRecording(const Section& s, BoatConfig& c) {
  std::string folder, trajectory;
  s.get("folder", folder);
  s.get("budget_gb", c.recording_budget_gb);
  s.get("rotate_s", c.recording_rotate_s);
  s.get("trajectory_log", trajectory);
  c.recording_folder = folder, c.trajectory_log = trajectory;
  if (!(c.recording_budget_gb > 0.0)) throw InputError(s.at("budget_gb") + ": must be positive");
  if (!(c.recording_rotate_s > 0.0)) throw InputError(s.at("rotate_s") + ": must be positive");
}

YAML::Node mountingNode(const Eigen::Isometry3d& T) {
  YAML::Node n;
  const Eigen::Vector3d t = T.translation();
  const Eigen::Quaterniond q(T.linear());
  n["translation_m"] = std::vector<double>{t.x(), t.y(), t.z()};
  n["rotation_xyzw"] = std::vector<double>{q.x(), q.y(), q.z(), q.w()};
  n["translation_m"].SetStyle(YAML::EmitterStyle::Flow);
  n["rotation_xyzw"].SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

YAML::Node fromJson(const nlohmann::json& j) {
  YAML::Node n;
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) n[key] = fromJson(value);
  } else if (j.is_array()) {
    for (const auto& value : j) n.push_back(fromJson(value));
  } else if (j.is_number()) {
    n = j.get<double>();
  } else {
    n = j.get<std::string>();
  }
  return n;
}

}  // namespace

const BoatLidar& BoatConfig::odometryLidar() const {
  for (const auto& l : lidars)
    if (l.odometry) return l;
  throw InputError("boat " + boat_id + ": no LiDAR with role odometry");
}

BoatConfig readBoatConfig(const std::filesystem::path& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::Exception& error) {
    throw InputError(path.string() + ": " + error.what());
  }
  const Section s(root, path.string(), {"boat_id", "map_frame", "water_level_m", "lidars", "gnss", "shore", "recording", "outputs"});
  BoatConfig c;
  s.get("boat_id", c.boat_id);
  s.get("water_level_m", c.water_level_m);
  if (!s.has("map_frame")) throw InputError(s.at("map_frame") + ": required (the map's projection, as its map.json)");
  c.projection = geo::projectionSpecFromJson(toJson(root["map_frame"]), s.at("map_frame"));
  if (!s.has("lidars") || !root["lidars"].IsSequence()) throw InputError(s.at("lidars") + ": required, a list");
  for (std::size_t i = 0; i < root["lidars"].size(); ++i)
    c.lidars.push_back(readLidar(Section(root["lidars"][i], s.at("lidars") + "[" + std::to_string(i) + "]",
                                         {"name", "model", "role", "bind_address", "data_port", "position_port", "calibration", "mounting"})));
  std::size_t odometry = 0;
  for (const auto& l : c.lidars) odometry += l.odometry ? 1 : 0;
  if (odometry != 1) throw InputError(s.at("lidars") + ": exactly one LiDAR needs role odometry, " + std::to_string(odometry) + " have it");
  if (s.has("gnss")) readGnss(s.child("gnss", {"source", "gpsd_host", "gpsd_port", "device", "baud", "epoch_quiet_s", "antenna"}), c);
  if (s.has("shore")) readShore(s.child("shore", {"dds_profile", "dds_domain", "upload_every", "tile_cache", "tile_radius_m"}), c);
  if (s.has("recording")) readRecording(s.child("recording", {"folder", "budget_gb", "rotate_s", "trajectory_log"}), c);
  if (s.has("outputs")) readOutputs(s.child("outputs", {"nmea_udp", "nmea_serial", "nmea_baud", "nmea_talker"}), c);
  return c;
}

void writeBoatConfig(const std::filesystem::path& path, const BoatConfig& c) {
  YAML::Node root;
  root["boat_id"] = c.boat_id;
  root["map_frame"] = fromJson(geo::toJson(c.projection));
  root["water_level_m"] = c.water_level_m;
  for (const auto& l : c.lidars) {
    YAML::Node n;
    n["name"] = l.name, n["model"] = l.model, n["role"] = l.odometry ? "odometry" : "other";
    n["bind_address"] = l.bind_address, n["data_port"] = l.data_port, n["position_port"] = l.position_port;
    if (!l.calibration.empty()) n["calibration"] = l.calibration.string();
    n["mounting"] = mountingNode(l.T_body_sensor);
    root["lidars"].push_back(n);
  }
  YAML::Node gnss;
  gnss["source"] = c.gnss.kind == LiveGnssSettings::Kind::kGpsd ? "gpsd" : c.gnss.kind == LiveGnssSettings::Kind::kSerial ? "serial" : "none";
  gnss["gpsd_host"] = c.gnss.gpsd.host, gnss["gpsd_port"] = c.gnss.gpsd.port;
  if (!c.gnss.serial.device.empty()) gnss["device"] = c.gnss.serial.device.string(), gnss["baud"] = c.gnss.serial.baud;
  gnss["epoch_quiet_s"] = c.gnss.epoch_quiet_s;
  gnss["antenna"] = mountingNode(c.T_body_antenna);
  root["gnss"] = gnss;
  root["shore"]["dds_domain"] = c.dds_domain;
  if (!c.dds_profile.empty()) root["shore"]["dds_profile"] = c.dds_profile.string();
  root["shore"]["upload_every"] = c.upload_every;
  if (!c.tile_cache.empty()) root["shore"]["tile_cache"] = c.tile_cache.string(), root["shore"]["tile_radius_m"] = c.tile_radius_m;
  if (!c.recording_folder.empty()) {
    root["recording"]["folder"] = c.recording_folder.string();
    root["recording"]["budget_gb"] = c.recording_budget_gb, root["recording"]["rotate_s"] = c.recording_rotate_s;
  }
  if (!c.trajectory_log.empty()) root["recording"]["trajectory_log"] = c.trajectory_log.string();
  if (!c.nmea_output.udp.empty()) root["outputs"]["nmea_udp"] = c.nmea_output.udp;
  if (!c.nmea_output.serial.empty()) root["outputs"]["nmea_serial"] = c.nmea_output.serial.string();
  if (root["outputs"]) root["outputs"]["nmea_baud"] = c.nmea_output.baud, root["outputs"]["nmea_talker"] = c.nmea_output.talker;
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << root;
  io::writeFileAtomically(path, std::string(out.c_str()) + "\n");
}

BoatConfig boatConfigOf(const dataset::PassDataset& pass, const std::string& odometry_lidar, int port_offset) {
  const auto& m = pass.manifest();
  BoatConfig c;
  c.projection = m.projection;
  c.water_level_m = m.water_level_m;
  c.T_body_antenna = m.gnss.T_body_antenna;
  m.lidar(odometry_lidar);  // InputError naming it when the pass has none
  for (const auto& entry : m.lidars) {
    BoatLidar l;
    l.name = entry.name, l.model = entry.model, l.odometry = entry.name == odometry_lidar;
    l.data_port = entry.data_port + port_offset, l.position_port = entry.position_port + port_offset;
    l.bind_address = "127.0.0.1";
    if (!entry.calibration.empty()) l.calibration = std::filesystem::absolute(pass.resolve(entry.calibration));
    l.T_body_sensor = entry.T_body_sensor;
    c.lidars.push_back(l);
  }
  return c;
}

LiveSettings liveSettingsOf(const BoatConfig& c) {
  LiveSettings live;
  for (const auto& l : c.lidars) {
    LiveLidarSettings s;
    s.name = l.name;
    s.model = *velodyne::parseVelodyneModel(l.model);
    s.calibration = l.calibration.empty() ? velodyne::nominalCalibration(s.model) : velodyne::readVelodyneCalibration(l.calibration, s.model);
    s.udp.bind_address = l.bind_address;
    s.udp.ports = {static_cast<std::uint16_t>(l.data_port), static_cast<std::uint16_t>(l.position_port)};
    live.lidars.push_back(std::move(s));
  }
  live.gnss = c.gnss;
  return live;
}

pipeline::BoatSetup boatSetupOf(const BoatConfig& c) {
  const BoatLidar& odometry = c.odometryLidar();
  pipeline::BoatSetup setup;
  setup.extrinsics = {c.T_body_antenna, odometry.T_body_sensor};
  setup.water_level_m = c.water_level_m;
  setup.lidar_rate_hz = 10.0;  // the Velodynes' default 600 rpm
  return setup;
}

}  // namespace rivermap::onboard
