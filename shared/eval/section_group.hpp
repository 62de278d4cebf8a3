#pragma once
// The rows of an evaluation: all poses, one row per cover kind, and the monotonous-wall poses, which overlap
// the cover rows (a featureless bank can run in the open or under a bridge).
#include <array>
#include <string_view>

#include "shared/core/section_kind.hpp"

namespace rivermap::eval {

enum class SectionGroup { kAll, kOpenSky, kShortCover, kLongCover, kMonotonousWall };

constexpr std::array<SectionGroup, 5> kAllSectionGroups = {SectionGroup::kAll, SectionGroup::kOpenSky,
                                                           SectionGroup::kShortCover, SectionGroup::kLongCover,
                                                           SectionGroup::kMonotonousWall};

constexpr std::string_view toString(SectionGroup group) {
  switch (group) {
    case SectionGroup::kAll: return "all";
    case SectionGroup::kOpenSky: return "open_sky";
    case SectionGroup::kShortCover: return "short_cover";
    case SectionGroup::kLongCover: return "long_cover";
    case SectionGroup::kMonotonousWall: return "monotonous_wall";
  }
  return "all";
}

constexpr bool belongsTo(SectionGroup group, const SectionLabel& label) {
  switch (group) {
    case SectionGroup::kAll: return true;
    case SectionGroup::kOpenSky: return label.cover == CoverKind::kOpenSky;
    case SectionGroup::kShortCover: return label.cover == CoverKind::kShortCover;
    case SectionGroup::kLongCover: return label.cover == CoverKind::kLongCover;
    case SectionGroup::kMonotonousWall: return label.monotonous_wall;
  }
  return false;
}

}  // namespace rivermap::eval
