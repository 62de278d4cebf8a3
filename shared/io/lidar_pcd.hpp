#pragma once
// Lidar sweeps and map clouds as PCD files (the Point Cloud Library's format), so that pcl_viewer, CloudCompare
// and PCL programs read what we write. Our own code, no PCL: it is a heavy dependency for a simple format.
//
// Writing: binary PCD v0.7, one sweep per file, HEIGHT 1 (unorganised).
// Reading: PCD v0.6/v0.7, DATA ascii | binary | binary_compressed (LZF), fields in any order, COUNT >= 1
// (the first element is used), TYPE F/U/I of SIZE 1/2/4/8 (F: 4 or 8). x y z are required; intensity, ring
// and t (also spelled "time" or "timestamp") are optional and 0 when absent; other fields are skipped.
// A floating-point time field is taken as seconds; an integer one as nanoseconds (Ouster's convention).
// Points with NaN or infinite coordinates are kept as read: filtering them is the odometry's job.
// Every malformed input throws InputError naming the file and the header field or the point index.
#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace rivermap::io {

struct LidarPoint {
  float x = 0, y = 0, z = 0;  ///< metres, sensor frame
  float intensity = 0;        ///< as the sensor reports it (unitless)
  std::uint16_t ring = 0;     ///< laser (channel) index
  float t = 0;                ///< seconds since the sweep's stamp
};

using LidarCloud = std::vector<LidarPoint>;

/// Binary PCD v0.7: FIELDS x y z intensity ring t, SIZE 4 4 4 4 2 4, TYPE F F F F U F. Atomic (temp + rename).
void writeLidarPcd(const std::filesystem::path& path, const LidarCloud& cloud);

/// Replaces `out`'s content, reusing its capacity (hot loops read thousands of frames into one cloud).
/// After an InputError `out`'s content is unspecified.
void readLidarPcd(const std::filesystem::path& path, LidarCloud& out);
LidarCloud readLidarPcd(const std::filesystem::path& path);

/// Map clouds: binary PCD v0.7 with FIELDS x y z (float32). Atomic.
void writeXyzPcd(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& points);

}  // namespace rivermap::io
