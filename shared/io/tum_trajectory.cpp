#include "shared/io/tum_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::io {

Trajectory readTum(const std::filesystem::path& path) {
  std::istringstream in(readFile(path));
  Trajectory trajectory;
  std::string line;
  static constexpr const char* kFieldNames[8] = {"t", "x", "y", "z", "qx", "qy", "qz", "qw"};
  for (size_t line_number = 1; std::getline(in, line); ++line_number) {
    const auto fields = splitFields(line, ' ');
    if (fields.empty() || fields.front().front() == '#') continue;
    const std::string where = path.string() + ":" + std::to_string(line_number);
    if (fields.size() != 8)
      throw InputError(where + ": expected 8 fields (t x y z qx qy qz qw), got " + std::to_string(fields.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parseDouble(fields[static_cast<size_t>(i)], where, kFieldNames[i]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw InputError(where + ": field q: quaternion norm " + std::to_string(q.norm()) + " is not 1");
    if (!trajectory.empty() && v[0] < trajectory.back().stamp_s)
      throw InputError(where + ": field t: time " + std::string(fields[0]) + " goes backwards");
    StampedPose pose;
    pose.stamp_s = v[0];
    pose.T_map_frame.linear() = q.normalized().toRotationMatrix();
    pose.T_map_frame.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    trajectory.push_back(pose);
  }
  return trajectory;
}

void writeTum(const std::filesystem::path& path, const Trajectory& trajectory) {
  AtomicFile file(path);
  auto& out = file.stream();
  out << "# t x y z qx qy qz qw  (UTC s, map frame m)\n";
  char buffer[256];
  for (const auto& pose : trajectory) {
    const Eigen::Vector3d p = pose.T_map_frame.translation();
    const Eigen::Quaterniond q(pose.T_map_frame.rotation());
    std::snprintf(buffer, sizeof(buffer), "%.6f %.4f %.4f %.4f %.9f %.9f %.9f %.9f\n", pose.stamp_s, p.x(), p.y(),
                  p.z(), q.x(), q.y(), q.z(), q.w());
    out << buffer;
  }
  file.commit();
}

}  // namespace rivermap::io
