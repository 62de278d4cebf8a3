#pragma once
// Between the IDL's plain C structs and the Eigen types the code works in: stamps, poses, covariances.
#include <Eigen/Geometry>
#include <string>

#include "rivermap/common.h"
#include "rivermap/relocalization.h"

namespace rivermap::dds {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

rivermap_msg_Stamp toStamp(double stamp_s);
double toSeconds(const rivermap_msg_Stamp& stamp);

void toMessage(const Eigen::Isometry3d& T, const Matrix6d& covariance, rivermap_msg_PoseWithCovariance& out);
Eigen::Isometry3d toIsometry(const rivermap_msg_Pose& pose);
Matrix6d toCovariance(const rivermap_msg_PoseWithCovariance& pose);

/// "ok", "degenerate", "no_map", "failed", "rejected", "busy" ("unknown" for a value this build does not know).
const char* toString(rivermap_msg_CorrectionStatus status);

/// Copies a string into a bounded IDL char array, truncating, always terminated.
template <std::size_t N>
void copyBounded(char (&field)[N], const std::string& text) {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  text.copy(field, n);
  field[n] = '\0';
}

/// A bounded IDL char array as a string, ending at its terminator or at the array's end if a malformed sample
/// left it without one.
template <std::size_t N>
std::string fromBounded(const char (&field)[N]) {
  std::size_t n = 0;
  while (n < N && field[n] != '\0') ++n;
  return std::string(field, n);
}

}  // namespace rivermap::dds
