#include "shared/dataset/frame_index.hpp"

#include <cstdio>
#include <sstream>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::dataset {

namespace {
constexpr const char* kHeader = "index,stamp_s,file,points";
}

void writeFrameIndex(const std::filesystem::path& path, const std::vector<FrameEntry>& frames) {
  io::AtomicFile file(path);
  file.stream() << kHeader << '\n';
  char line[256];
  for (const auto& f : frames) {
    std::snprintf(line, sizeof(line), "%zu,%.6f,%s,%zu\n", f.index, f.stamp_s, f.file.c_str(), f.points);
    file.stream() << line;
  }
  file.commit();
}

std::vector<FrameEntry> readFrameIndex(const std::filesystem::path& path) {
  std::istringstream in(io::readFile(path));
  std::string line;
  const bool has_header = static_cast<bool>(std::getline(in, line));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (!has_header || line != kHeader)
    throw InputError(path.string() + ":1: expected header '" + kHeader + "'");
  std::vector<FrameEntry> frames;
  for (size_t number = 2; std::getline(in, line); ++number) {
    if (line.empty() || line == "\r") continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    const auto fields = io::splitFields(line, ',');
    if (fields.size() != 4) throw InputError(where + ": expected 4 fields, got " + std::to_string(fields.size()));
    FrameEntry f;
    f.index = static_cast<size_t>(io::parseInteger(fields[0], where, "index"));
    f.stamp_s = io::parseDouble(fields[1], where, "stamp_s");
    f.file = std::string(fields[2]);
    f.points = static_cast<size_t>(io::parseInteger(fields[3], where, "points"));
    if (f.file.empty() || f.file.find('/') != std::string::npos || f.file.find("..") != std::string::npos)
      throw InputError(where + ": field file: '" + f.file + "' is not a plain file name");
    if (!frames.empty() && f.stamp_s <= frames.back().stamp_s)
      throw InputError(where + ": field stamp_s: " + std::string(fields[1]) + " does not increase");
    frames.push_back(f);
  }
  return frames;
}

}  // namespace rivermap::dataset
