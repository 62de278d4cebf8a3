#pragma once
// The frame index of one LiDAR (frames.csv): "index,stamp_s,file,points" per sweep, stamp = first firing.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace rivermap::dataset {

struct FrameEntry {
  std::size_t index = 0;
  double stamp_s = 0.0;  ///< UTC seconds since the Unix epoch of the sweep's first firing
  std::string file;      ///< PCD file name, relative to the frames folder
  std::size_t points = 0;
};

void writeFrameIndex(const std::filesystem::path& path, const std::vector<FrameEntry>& frames);
/// Throws InputError naming the file, line and field; stamps must increase.
std::vector<FrameEntry> readFrameIndex(const std::filesystem::path& path);

}  // namespace rivermap::dataset
