#pragma once
// What kind of river section a timestamp belongs to. The cover kind comes from the structure above the boat;
// the monotonous-wall flag is separate because a featureless bank can run in the open or under cover.
#include <optional>
#include <string_view>

namespace rivermap {

enum class CoverKind { kOpenSky, kShortCover, kLongCover };

constexpr std::string_view toString(CoverKind kind) {
  switch (kind) {
    case CoverKind::kOpenSky: return "open_sky";
    case CoverKind::kShortCover: return "short_cover";
    case CoverKind::kLongCover: return "long_cover";
  }
  return "open_sky";
}

inline std::optional<CoverKind> parseCoverKind(std::string_view text) {
  if (text == "open_sky") return CoverKind::kOpenSky;
  if (text == "short_cover") return CoverKind::kShortCover;
  if (text == "long_cover") return CoverKind::kLongCover;
  return std::nullopt;
}

struct SectionLabel {
  double stamp_s = 0.0;         ///< UTC seconds since the Unix epoch
  CoverKind cover = CoverKind::kOpenSky;
  bool monotonous_wall = false;  ///< the nearest bank within sight has no feature for >= 80 m
};

}  // namespace rivermap
