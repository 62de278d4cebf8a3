#pragma once
// The compact scan encoding of ScanUpload (int16 triplets times scale_m) and the checks a server applies to
// an upload before it trusts any field: a sample that passes DDS's bounds can still be malformed.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rivermap/relocalization.h"

namespace rivermap::dds {

constexpr float kDefaultScanScale_m = 0.005f;  ///< +-163 m in int16, below the LiDAR's range noise

/// The scan a boat uploads: one point per voxel (the first one met), at most `max_points` (an even stride
/// over the rest keeps the spatial spread). `out` is reused.
void downsampleForUpload(const std::vector<Eigen::Vector3d>& points, double voxel_m, std::size_t max_points,
                         std::vector<Eigen::Vector3d>& out);

/// Quantizes sensor-frame points into `xyz_q` (reused). Non-finite points and points beyond the int16
/// range are left out; returns how many were left out.
std::size_t encodeScan(const std::vector<Eigen::Vector3d>& points_sensor, float scale_m, std::vector<int16_t>& xyz_q);

/// Empty when the upload is well-formed; otherwise the reason, naming the field (e.g. "xyz_q: length 10
/// is not a multiple of 3"). Checks the boat id, the scale, the point count, the stamp, and that the prior
/// pose and covariance are finite, the quaternion unit length and the covariance diagonal positive.
std::string validateUpload(const rivermap_msg_ScanUpload& upload);

/// The points of a valid upload in the sensor frame (into `points`, reused).
void decodeScan(const rivermap_msg_ScanUpload& upload, std::vector<Eigen::Vector3d>& points);

}  // namespace rivermap::dds
