#include "shared/io/section_labels_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/text_fields.hpp"

namespace rivermap::io {

namespace {
constexpr std::string_view kHeader = "stamp_s,cover,monotonous_wall";
}

std::vector<SectionLabel> readSectionLabels(const std::filesystem::path& path) {
  std::istringstream in(readFile(path));
  std::string line;
  const bool has_header = static_cast<bool>(std::getline(in, line));
  if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF files from spreadsheets
  // The whole line must match: a prefix test accepted "monotonous_wall_x" and other headers.
  if (!has_header || line != kHeader)
    throw InputError(path.string() + ":1: expected header '" + std::string(kHeader) + "'");
  std::vector<SectionLabel> labels;
  for (size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty() || line == "\r") continue;
    const std::string where = path.string() + ":" + std::to_string(line_number);
    const auto fields = splitFields(line, ',');
    if (fields.size() != 3) throw InputError(where + ": expected 3 fields, got " + std::to_string(fields.size()));
    SectionLabel label;
    label.stamp_s = parseDouble(fields[0], where, "stamp_s");
    const auto cover = parseCoverKind(fields[1]);
    if (!cover) throw InputError(where + ": field cover: unknown kind '" + std::string(fields[1]) + "'");
    label.cover = *cover;
    const long long flag = parseInteger(fields[2], where, "monotonous_wall");
    if (flag != 0 && flag != 1) throw InputError(where + ": field monotonous_wall: must be 0 or 1");
    label.monotonous_wall = flag == 1;
    if (!labels.empty() && label.stamp_s < labels.back().stamp_s)
      throw InputError(where + ": field stamp_s: time goes backwards");
    labels.push_back(label);
  }
  return labels;
}

void writeSectionLabels(const std::filesystem::path& path, const std::vector<SectionLabel>& labels) {
  AtomicFile file(path);
  file.stream() << kHeader << '\n';
  char buffer[96];
  for (const auto& label : labels) {
    std::snprintf(buffer, sizeof(buffer), "%.6f,%s,%d\n", label.stamp_s, toString(label.cover).data(),
                  label.monotonous_wall ? 1 : 0);
    file.stream() << buffer;
  }
  file.commit();
}

const SectionLabel& labelAt(const std::vector<SectionLabel>& labels, double stamp_s) {
  auto after = std::upper_bound(labels.begin(), labels.end(), stamp_s,
                                [](double t, const SectionLabel& label) { return t < label.stamp_s; });
  return after == labels.begin() ? labels.front() : *std::prev(after);
}

}  // namespace rivermap::io
