#include "shared/velodyne/velodyne_calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"

namespace rivermap::velodyne {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// HDL-32E manual, laser id order.
constexpr double kHdl32Vertical_deg[32] = {-30.67, -9.33, -29.33, -8.00, -28.00, -6.67, -26.67, -5.33,
                                           -25.33, -4.00, -24.00, -2.67, -22.67, -1.33, -21.33, 0.00,
                                           -20.00, 1.33,  -18.67, 2.67,  -17.33, 4.00,  -16.00, 5.33,
                                           -14.67, 6.67,  -13.33, 8.00,  -12.00, 9.33,  -10.67, 10.67};
// VLP-32C manual: elevation and azimuth offset (positive = fires clockwise of the block azimuth).
constexpr double kVlp32Vertical_deg[32] = {-25.0,  -1.0,   -1.667, -15.639, -11.31, 0.0,    -0.667, -8.843,
                                           -7.254, 0.333,  -0.333, -6.148,  -5.333, 1.333,  0.667,  -4.0,
                                           -4.667, 1.667,  1.0,    -3.667,  -3.333, 3.333,  2.333,  -2.667,
                                           -3.0,   7.0,    4.667,  -2.333,  -2.0,   15.0,   10.333, -1.333};
constexpr double kVlp32Azimuth_deg[32] = {1.4, -4.2, 1.4, -1.4, 1.4, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4,
                                          -1.4, 4.2, -1.4, 4.2, -1.4, 1.4, -4.2, 1.4, -4.2, 4.2, -1.4,
                                          1.4, -1.4, 1.4, -1.4, 1.4, -4.2, 4.2, -1.4, 1.4, -1.4};

double vlp16Vertical_deg(int laser) { return laser % 2 == 0 ? -15.0 + laser : laser; }  // -15, 1, -13, 3, ...

double number(const YAML::Node& laser, const char* key, const std::string& where, bool required) {
  const YAML::Node value = laser[key];
  if (!value) {
    if (required) throw InputError(where + ": missing field '" + key + "'");
    return 0.0;
  }
  try {
    const double v = value.as<double>();
    if (!std::isfinite(v)) throw InputError(where + ": field '" + key + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    throw InputError(where + ": field '" + key + "' is not a number ('" + value.Scalar() + "')");
  }
}

LaserCalibration readLaser(const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) throw InputError(where + ": not a map");
  LaserCalibration laser;
  const double id = number(node, "laser_id", where, true);
  // Bounded before the cast (no Velodyne has 1024 lasers): a larger double does not fit an int.
  if (id != std::floor(id) || id < 0 || id >= 1024) throw InputError(where + ": laser_id " + std::to_string(id) + " is no index");
  laser.laser_id = static_cast<int>(id);
  laser.rot_correction_rad = number(node, "rot_correction", where, true);
  laser.vert_correction_rad = number(node, "vert_correction", where, true);
  laser.dist_correction_m = number(node, "dist_correction", where, false);
  laser.dist_correction_x_m = number(node, "dist_correction_x", where, false);
  laser.dist_correction_y_m = number(node, "dist_correction_y", where, false);
  laser.vert_offset_correction_m = number(node, "vert_offset_correction", where, false);
  laser.horiz_offset_correction_m = number(node, "horiz_offset_correction", where, false);
  if (const YAML::Node two_pt = node["two_pt_correction_available"]) laser.two_pt_correction_available = two_pt.as<bool>(false);
  return laser;
}

// Every id 0..count-1 exactly once, in id order.
std::vector<LaserCalibration> byLaserId(const std::vector<LaserCalibration>& read, int count,
                                        const std::string& where, VelodyneModel model) {
  std::vector<LaserCalibration> lasers(static_cast<size_t>(count));
  std::vector<bool> seen(static_cast<size_t>(count), false);
  for (const auto& laser : read) {
    if (laser.laser_id >= count)
      throw InputError(where + ": laser_id " + std::to_string(laser.laser_id) + " is out of range: a " +
                       std::string(toString(model)) + " has lasers 0.." + std::to_string(count - 1));
    if (seen[static_cast<size_t>(laser.laser_id)])
      throw InputError(where + ": laser_id " + std::to_string(laser.laser_id) + " appears twice");
    seen[static_cast<size_t>(laser.laser_id)] = true;
    lasers[static_cast<size_t>(laser.laser_id)] = laser;
  }
  for (int id = 0; id < count; ++id)
    if (!seen[static_cast<size_t>(id)])
      throw InputError(where + ": laser_id " + std::to_string(id) + " is missing (a " + std::string(toString(model)) +
                       " has lasers 0.." + std::to_string(count - 1) + ")");
  return lasers;
}

VelodyneCalibration calibrationFromYaml(const YAML::Node& root, const std::string& where, VelodyneModel model) {
  const YAML::Node lasers = root["lasers"];
  if (!lasers || !lasers.IsSequence()) throw InputError(where + ": missing field 'lasers' (a sequence of lasers)");
  const int count = laserCount(model);
  if (const YAML::Node num = root["num_lasers"]) {
    const double declared = number(root, "num_lasers", where, true);
    if (declared != count)
      throw InputError(where + ": num_lasers is " + num.Scalar() + ", a " + std::string(toString(model)) + " has " +
                       std::to_string(count));
  }
  std::vector<LaserCalibration> read;
  for (size_t i = 0; i < lasers.size(); ++i) read.push_back(readLaser(lasers[i], where + ": lasers[" + std::to_string(i) + "]"));

  VelodyneCalibration calibration;
  calibration.distance_resolution_m = root["distance_resolution"]
                                          ? number(root, "distance_resolution", where, true)
                                          : defaultDistanceResolution_m(model);
  if (!(calibration.distance_resolution_m > 0.0))
    throw InputError(where + ": distance_resolution must be positive");
  calibration.lasers = byLaserId(read, count, where, model);
  assignRingsByElevation(calibration);
  return calibration;
}

}  // namespace

VelodyneCalibration readVelodyneCalibration(const std::filesystem::path& path, VelodyneModel model) {
  const std::string where = path.string();
  try {
    return calibrationFromYaml(YAML::LoadFile(path.string()), where, model);
  } catch (const YAML::BadFile&) {
    throw InputError(where + ": cannot open");
  } catch (const YAML::Exception& error) {  // also a document of another shape (a scalar where a map belongs)
    throw InputError(where + ": YAML: " + error.what());
  }
}

VelodyneCalibration nominalCalibration(VelodyneModel model) {
  VelodyneCalibration calibration;
  calibration.distance_resolution_m = defaultDistanceResolution_m(model);
  for (int id = 0; id < laserCount(model); ++id) {
    LaserCalibration laser;
    laser.laser_id = id;
    switch (model) {
      case VelodyneModel::kVlp16: laser.vert_correction_rad = vlp16Vertical_deg(id) * kDegToRad; break;
      case VelodyneModel::kVlp32c:
        laser.vert_correction_rad = kVlp32Vertical_deg[id] * kDegToRad;
        laser.rot_correction_rad = -kVlp32Azimuth_deg[id] * kDegToRad;  // ROS subtracts rot_correction
        break;
      case VelodyneModel::kHdl32e: laser.vert_correction_rad = kHdl32Vertical_deg[id] * kDegToRad; break;
    }
    calibration.lasers.push_back(laser);
  }
  assignRingsByElevation(calibration);
  return calibration;
}

void writeVelodyneCalibration(const std::filesystem::path& path, const VelodyneCalibration& calibration) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap << YAML::Key << "distance_resolution" << YAML::Value << calibration.distance_resolution_m;
  out << YAML::Key << "num_lasers" << YAML::Value << calibration.lasers.size();
  out << YAML::Key << "lasers" << YAML::Value << YAML::BeginSeq;
  for (const auto& laser : calibration.lasers) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "laser_id" << YAML::Value << laser.laser_id;
    out << YAML::Key << "rot_correction" << YAML::Value << laser.rot_correction_rad;
    out << YAML::Key << "vert_correction" << YAML::Value << laser.vert_correction_rad;
    out << YAML::Key << "dist_correction" << YAML::Value << laser.dist_correction_m;
    out << YAML::Key << "dist_correction_x" << YAML::Value << laser.dist_correction_x_m;
    out << YAML::Key << "dist_correction_y" << YAML::Value << laser.dist_correction_y_m;
    out << YAML::Key << "two_pt_correction_available" << YAML::Value << laser.two_pt_correction_available;
    out << YAML::Key << "vert_offset_correction" << YAML::Value << laser.vert_offset_correction_m;
    out << YAML::Key << "horiz_offset_correction" << YAML::Value << laser.horiz_offset_correction_m;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  io::writeFileAtomically(path, std::string(out.c_str()) + "\n");
}

void assignRingsByElevation(VelodyneCalibration& calibration) {
  auto& lasers = calibration.lasers;
  std::vector<size_t> order(lasers.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return lasers[a].vert_correction_rad < lasers[b].vert_correction_rad;
  });
  for (size_t rank = 0; rank < order.size(); ++rank) lasers[order[rank]].ring = static_cast<std::uint16_t>(rank);
}

}  // namespace rivermap::velodyne
