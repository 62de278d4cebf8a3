#include "shared/dds/scan_codec.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_set>

namespace rivermap::dds {

void downsampleForUpload(const std::vector<Eigen::Vector3d>& points, double voxel_m, std::size_t max_points,
                         std::vector<Eigen::Vector3d>& out) {
  thread_local std::unordered_set<std::uint64_t> seen;  // reused: no allocation per upload once grown
  out.clear();
  seen.clear();
  const double inverse = 1.0 / voxel_m;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const auto ix = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.x() * inverse)) & 0x1fffff);
    const auto iy = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.y() * inverse)) & 0x1fffff);
    const auto iz = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p.z() * inverse)) & 0x1fffff);
    if (seen.insert(ix | iy << 21 | iz << 42).second) out.push_back(p);
  }
  if (out.size() > max_points) {
    const double step = static_cast<double>(out.size()) / static_cast<double>(max_points);
    for (std::size_t i = 0; i < max_points; ++i) out[i] = out[static_cast<std::size_t>(static_cast<double>(i) * step)];
    out.resize(max_points);
  }
}

std::size_t encodeScan(const std::vector<Eigen::Vector3d>& points_sensor, float scale_m, std::vector<int16_t>& xyz_q) {
  xyz_q.clear();
  xyz_q.reserve(3 * points_sensor.size());
  const double inverse = 1.0 / static_cast<double>(scale_m);
  constexpr double kLimit = std::numeric_limits<int16_t>::max();
  std::size_t left_out = 0;
  for (const auto& p : points_sensor) {
    const Eigen::Vector3d q = (p * inverse).array().round();
    if (!q.allFinite() || q.cwiseAbs().maxCoeff() > kLimit) {
      ++left_out;
      continue;
    }
    for (int i = 0; i < 3; ++i) xyz_q.push_back(static_cast<int16_t>(q[i]));
  }
  return left_out;
}

std::string validateUpload(const rivermap_msg_ScanUpload& upload) {
  const std::size_t id_length = strnlen(upload.boat_id, sizeof(upload.boat_id));
  if (id_length == 0) return "boat_id: empty";
  if (id_length == sizeof(upload.boat_id)) return "boat_id: not terminated";
  if (!(std::isfinite(upload.scale_m) && upload.scale_m > 0.0f && upload.scale_m <= 1.0f))
    return "scale_m: " + std::to_string(upload.scale_m) + " is not in (0, 1] m";
  if (upload.xyz_q._length % 3 != 0)
    return "xyz_q: length " + std::to_string(upload.xyz_q._length) + " is not a multiple of 3";
  if (upload.xyz_q._length == 0) return "xyz_q: the scan is empty";
  if (upload.xyz_q._length > 3 * rivermap_msg_kMaxScanPoints)
    return "xyz_q: " + std::to_string(upload.xyz_q._length / 3) + " points, more than " +
           std::to_string(rivermap_msg_kMaxScanPoints);
  if (upload.xyz_q._buffer == nullptr) return "xyz_q: no data";
  if (upload.scan_stamp.nanosec >= 1000000000u) return "scan_stamp.nanosec: " + std::to_string(upload.scan_stamp.nanosec);
  const auto& pose = upload.prior.pose;
  for (double v : pose.position_m)
    if (!std::isfinite(v)) return "prior.pose.position_m: not finite";
  double norm2 = 0.0;
  for (double v : pose.orientation_xyzw) {
    if (!std::isfinite(v)) return "prior.pose.orientation_xyzw: not finite";
    norm2 += v * v;
  }
  if (std::abs(std::sqrt(norm2) - 1.0) > 1e-3) return "prior.pose.orientation_xyzw: not a unit quaternion";
  for (int i = 0; i < 36; ++i)
    if (!std::isfinite(upload.prior.covariance[i])) return "prior.covariance[" + std::to_string(i) + "]: not finite";
  for (int i = 0; i < 6; ++i)
    if (!(upload.prior.covariance[7 * i] > 0.0))
      return "prior.covariance[" + std::to_string(7 * i) + "]: the diagonal must be positive";
  return {};
}

void decodeScan(const rivermap_msg_ScanUpload& upload, std::vector<Eigen::Vector3d>& points) {
  const std::size_t n = upload.xyz_q._length / 3;
  points.resize(n);
  const double scale = upload.scale_m;
  const int16_t* q = upload.xyz_q._buffer;
  for (std::size_t i = 0; i < n; ++i) points[i] = scale * Eigen::Vector3d(q[3 * i], q[3 * i + 1], q[3 * i + 2]);
}

}  // namespace rivermap::dds
