#pragma once
// Section labels of a pass: "stamp_s,cover,monotonous_wall" per line after a header, cover one of
// open_sky | short_cover | long_cover, monotonous_wall 0 or 1. Sorted by time.
#include <filesystem>
#include <vector>

#include "shared/core/section_kind.hpp"

namespace rivermap::io {

std::vector<SectionLabel> readSectionLabels(const std::filesystem::path& path);
void writeSectionLabels(const std::filesystem::path& path, const std::vector<SectionLabel>& labels);

/// The label in force at `stamp_s` (the last one at or before it; the first one before the start).
/// `labels` must be non-empty and sorted.
const SectionLabel& labelAt(const std::vector<SectionLabel>& labels, double stamp_s);

}  // namespace rivermap::io
