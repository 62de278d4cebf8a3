#include "shared/dds/message_conversions.hpp"

#include <cmath>

namespace rivermap::dds {

rivermap_msg_Stamp toStamp(double stamp_s) {
  rivermap_msg_Stamp stamp{};
  const double whole = std::floor(stamp_s);
  stamp.sec = static_cast<int64_t>(whole);
  auto nanosec = static_cast<int64_t>(std::llround((stamp_s - whole) * 1e9));
  if (nanosec >= 1000000000) {  // rounding up to the next second
    stamp.sec += 1;
    nanosec -= 1000000000;
  }
  stamp.nanosec = static_cast<uint32_t>(nanosec);
  return stamp;
}

double toSeconds(const rivermap_msg_Stamp& stamp) {
  return static_cast<double>(stamp.sec) + 1e-9 * static_cast<double>(stamp.nanosec);
}

void toMessage(const Eigen::Isometry3d& T, const Matrix6d& covariance, rivermap_msg_PoseWithCovariance& out) {
  const Eigen::Quaterniond q(T.rotation());
  for (int i = 0; i < 3; ++i) out.pose.position_m[i] = T.translation()[i];
  out.pose.orientation_xyzw[0] = q.x();
  out.pose.orientation_xyzw[1] = q.y();
  out.pose.orientation_xyzw[2] = q.z();
  out.pose.orientation_xyzw[3] = q.w();
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out.covariance[6 * r + c] = covariance(r, c);
}

Eigen::Isometry3d toIsometry(const rivermap_msg_Pose& pose) {
  Eigen::Quaterniond q(pose.orientation_xyzw[3], pose.orientation_xyzw[0], pose.orientation_xyzw[1],
                       pose.orientation_xyzw[2]);
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position_m[0], pose.position_m[1], pose.position_m[2]);
  return T;
}

Matrix6d toCovariance(const rivermap_msg_PoseWithCovariance& pose) {
  Matrix6d covariance;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) covariance(r, c) = pose.covariance[6 * r + c];
  return covariance;
}

const char* toString(rivermap_msg_CorrectionStatus status) {
  switch (status) {
    case rivermap_msg_CORRECTION_OK: return "ok";
    case rivermap_msg_CORRECTION_DEGENERATE: return "degenerate";
    case rivermap_msg_CORRECTION_NO_MAP: return "no_map";
    case rivermap_msg_CORRECTION_FAILED: return "failed";
    case rivermap_msg_CORRECTION_REJECTED: return "rejected";
    case rivermap_msg_CORRECTION_BUSY: return "busy";
  }
  return "unknown";
}

}  // namespace rivermap::dds
