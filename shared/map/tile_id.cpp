#include "shared/map/tile_id.hpp"

#include <charconv>
#include <cmath>
#include <limits>

#include "shared/core/input_error.hpp"

namespace rivermap::map {

namespace {

std::int32_t tileIndex(double v_m, double tile_size_m, const char* axis) {
  const double index = std::floor(v_m / tile_size_m);
  if (!std::isfinite(index) || index < std::numeric_limits<std::int32_t>::min() ||
      index > std::numeric_limits<std::int32_t>::max())
    throw InputError(std::string("tile index: map ") + axis + " = " + std::to_string(v_m) +
                     " m has no tile of size " + std::to_string(tile_size_m) + " m");
  return static_cast<std::int32_t>(index);
}

/// One signed decimal integer filling `text` exactly, without leading zeros or '+'.
std::optional<std::int32_t> parseIndex(std::string_view text) {
  const std::string_view digits = !text.empty() && text.front() == '-' ? text.substr(1) : text;
  if (digits.empty() || (digits.size() > 1 && digits.front() == '0') || text == "-0") return std::nullopt;
  std::int32_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

TileId tileOf(double x_m, double y_m, double tile_size_m) {
  return {tileIndex(x_m, tile_size_m, "x"), tileIndex(y_m, tile_size_m, "y")};
}

Eigen::Vector2d tileLowerLeft_m(TileId tile, double tile_size_m) {
  return {static_cast<double>(tile.ix) * tile_size_m, static_cast<double>(tile.iy) * tile_size_m};
}

bool tileContains(TileId tile, double tile_size_m, double x_m, double y_m) {
  const Eigen::Vector2d low = tileLowerLeft_m(tile, tile_size_m);
  return x_m >= low.x() && x_m < low.x() + tile_size_m && y_m >= low.y() && y_m < low.y() + tile_size_m;
}

std::string tileStem(TileId tile) { return "tile_" + std::to_string(tile.ix) + "_" + std::to_string(tile.iy); }

std::optional<TileId> parseTileStem(std::string_view stem) {
  constexpr std::string_view kPrefix = "tile_";
  if (stem.substr(0, kPrefix.size()) != kPrefix) return std::nullopt;
  const std::string_view rest = stem.substr(kPrefix.size());
  // The separator is the first '_' after the first character (which may be a '-').
  const std::size_t split = rest.find('_', 1);
  if (split == std::string_view::npos) return std::nullopt;
  const auto ix = parseIndex(rest.substr(0, split));
  const auto iy = parseIndex(rest.substr(split + 1));
  if (!ix || !iy) return std::nullopt;
  return TileId{*ix, *iy};
}

}  // namespace rivermap::map
