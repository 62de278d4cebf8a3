#pragma once
// TUM trajectory files ("t x y z qx qy qz qw" per line, '#' comments), the format evo and most SLAM
// evaluation tools read. Times are UTC seconds since the Unix epoch; positions in metres.
#include <filesystem>

#include "shared/core/trajectory.hpp"

namespace rivermap::io {

/// Throws InputError naming the file, the line and the field for malformed lines, non-finite values,
/// non-unit quaternions (|q| off 1 by more than 1e-3) or times that go backwards.
Trajectory readTum(const std::filesystem::path& path);

/// Writes atomically with microsecond times and 0.1 mm positions.
void writeTum(const std::filesystem::path& path, const Trajectory& trajectory);

}  // namespace rivermap::io
