#include "shared/dataset/pass_manifest.hpp"

#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"
#include "shared/geo/projection_json.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/json_file.hpp"

namespace rivermap::dataset {

namespace {

using nlohmann::json;

json transformToJson(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d t = T.translation();
  return {{"translation_m", {t.x(), t.y(), t.z()}}, {"rotation_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

const json& field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw InputError(where + ": missing field '" + key + "'");
  return object.at(key);
}

template <typename T>
T value(const json& object, const char* key, const std::string& where) {
  const json& v = field(object, key, where);
  try {
    return v.get<T>();
  } catch (const json::exception&) {
    throw InputError(where + ": field '" + key + "' has the wrong type (" + v.dump() + ")");
  }
}

Eigen::Isometry3d transformFromJson(const json& j, const std::string& where) {
  const auto t = value<std::vector<double>>(j, "translation_m", where);
  const auto q = value<std::vector<double>>(j, "rotation_xyzw", where);
  if (t.size() != 3) throw InputError(where + ": field 'translation_m' needs 3 numbers");
  if (q.size() != 4) throw InputError(where + ": field 'rotation_xyzw' needs 4 numbers");
  const Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
  if (std::abs(rotation.norm() - 1.0) > 1e-6) throw InputError(where + ": field 'rotation_xyzw' is not a unit quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

}  // namespace

const LidarEntry& PassManifest::lidar(const std::string& name) const {
  for (const auto& entry : lidars)
    if (entry.name == name) return entry;
  throw InputError("pass '" + pass + "': no lidar named '" + name + "'");
}

Eigen::Vector3d PassManifest::leverArmAntennaToLidar_m(const std::string& lidar_name) const {
  return lidar(lidar_name).T_body_sensor.translation() - gnss.T_body_antenna.translation();
}

void writeManifest(const std::filesystem::path& path, const PassManifest& m) {
  json lidars = json::array();
  for (const auto& l : m.lidars) {
    json entry = {{"name", l.name}, {"model", l.model}, {"rate_hz", l.rate_hz},
                  {"T_body_sensor", transformToJson(l.T_body_sensor)}, {"frames_dir", l.frames_dir},
                  {"ground_truth", l.ground_truth},
                  {"lever_arm_antenna_to_sensor_m", [&] {
                     const Eigen::Vector3d v = l.T_body_sensor.translation() - m.gnss.T_body_antenna.translation();
                     return std::vector<double>{v.x(), v.y(), v.z()};
                   }()}};
    if (!l.capture.empty())
      entry["capture"] = {{"file", l.capture}, {"calibration", l.calibration}, {"data_port", l.data_port},
                          {"position_port", l.position_port}};
    lidars.push_back(entry);
  }
  const json root = {
      {"format", "rivermap-pass"}, {"format_version", m.format_version}, {"scenario", m.scenario}, {"pass", m.pass},
      {"direction", m.direction}, {"start_utc", m.start_utc}, {"start_stamp_s", m.start_stamp_s},
      {"end_stamp_s", m.end_stamp_s}, {"water_level_m", m.water_level_m}, {"projection", geo::toJson(m.projection)},
      {"body_frame", "boat reference point on the water line; x forward, y left, z up"},
      {"lidars", lidars},
      {"gnss", {{"rate_hz", m.gnss.rate_hz}, {"T_body_antenna", transformToJson(m.gnss.T_body_antenna)},
                {"log", m.gnss.log}, {"ground_truth", m.gnss.ground_truth}}},
      {"body_ground_truth", m.body_ground_truth}, {"labels", m.labels}, {"gnss_truth", m.gnss_truth},
      {"world", m.world}, {"seed", m.seed}, {"world_seed", m.world_seed}};
  io::writeFileAtomically(path, root.dump(2) + "\n");
}

PassManifest readManifest(const std::filesystem::path& path) {
  const std::string where = path.string();
  const json root = io::readJsonFile(path);
  if (value<std::string>(root, "format", where) != "rivermap-pass")
    throw InputError(where + ": field 'format' is not 'rivermap-pass'");
  PassManifest m;
  m.format_version = value<int>(root, "format_version", where);
  if (m.format_version != kFormatVersion)
    throw InputError(where + ": field 'format_version' is " + std::to_string(m.format_version) + ", this build reads " +
                     std::to_string(kFormatVersion));
  m.scenario = value<std::string>(root, "scenario", where);
  m.pass = value<std::string>(root, "pass", where);
  m.direction = value<std::string>(root, "direction", where);
  m.start_utc = value<std::string>(root, "start_utc", where);
  m.start_stamp_s = value<double>(root, "start_stamp_s", where);
  m.end_stamp_s = value<double>(root, "end_stamp_s", where);
  m.water_level_m = value<double>(root, "water_level_m", where);
  m.projection = geo::projectionSpecFromJson(field(root, "projection", where), where + ": projection");
  const json& lidars = field(root, "lidars", where);
  for (size_t i = 0; i < lidars.size(); ++i) {
    const std::string at = where + ": lidars[" + std::to_string(i) + "]";
    LidarEntry l;
    l.name = value<std::string>(lidars[i], "name", at);
    l.model = value<std::string>(lidars[i], "model", at);
    l.rate_hz = value<double>(lidars[i], "rate_hz", at);
    l.T_body_sensor = transformFromJson(field(lidars[i], "T_body_sensor", at), at + ".T_body_sensor");
    l.frames_dir = value<std::string>(lidars[i], "frames_dir", at);
    l.ground_truth = value<std::string>(lidars[i], "ground_truth", at);
    if (lidars[i].contains("capture")) {  // optional: PCD sweeps without it
      const json& capture = lidars[i].at("capture");
      const std::string cat = at + ".capture";
      l.capture = value<std::string>(capture, "file", cat);
      l.calibration = value<std::string>(capture, "calibration", cat);
      l.data_port = value<int>(capture, "data_port", cat);
      l.position_port = value<int>(capture, "position_port", cat);
      for (int port : {l.data_port, l.position_port})
        if (port <= 0 || port > 65535) throw InputError(cat + ": port " + std::to_string(port) + " is not a UDP port");
    }
    m.lidars.push_back(l);
  }
  const json& gnss = field(root, "gnss", where);
  m.gnss.rate_hz = value<double>(gnss, "rate_hz", where + ": gnss");
  m.gnss.T_body_antenna = transformFromJson(field(gnss, "T_body_antenna", where + ": gnss"), where + ": gnss.T_body_antenna");
  m.gnss.log = value<std::string>(gnss, "log", where + ": gnss");
  m.gnss.ground_truth = value<std::string>(gnss, "ground_truth", where + ": gnss");
  m.body_ground_truth = value<std::string>(root, "body_ground_truth", where);
  m.labels = value<std::string>(root, "labels", where);
  m.gnss_truth = value<std::string>(root, "gnss_truth", where);
  m.world = value<std::string>(root, "world", where);
  m.seed = value<unsigned>(root, "seed", where);
  m.world_seed = root.contains("world_seed") ? value<unsigned>(root, "world_seed", where) : m.seed;
  return m;
}

}  // namespace rivermap::dataset
