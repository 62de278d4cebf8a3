#pragma once
// Tile addressing of a map folder: square tiles aligned to the map axes. Tile (ix, iy) covers
// [ix * size, (ix + 1) * size) x [iy * size, (iy + 1) * size) in map x / y (metres), every height.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rivermap::map {

struct TileId {
  std::int32_t ix = 0;
  std::int32_t iy = 0;
};

inline bool operator==(TileId a, TileId b) { return a.ix == b.ix && a.iy == b.iy; }
inline bool operator!=(TileId a, TileId b) { return !(a == b); }
/// Row-major from the south-west: by iy, then ix (the order tiles are listed in map.json).
inline bool operator<(TileId a, TileId b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; }

/// The tile holding map point (x, y). Throws InputError for a non-finite coordinate or one beyond the int32 range.
TileId tileOf(double x_m, double y_m, double tile_size_m);

/// The south-west (lower-left) corner of a tile, map frame.
Eigen::Vector2d tileLowerLeft_m(TileId tile, double tile_size_m);

/// Whether (x, y) lies in the tile's half-open square.
bool tileContains(TileId tile, double tile_size_m, double x_m, double y_m);

/// File stem "tile_<ix>_<iy>", e.g. "tile_-3_2".
std::string tileStem(TileId tile);
/// The inverse of tileStem; nullopt for anything else (no leading zeros, no '+').
std::optional<TileId> parseTileStem(std::string_view stem);

}  // namespace rivermap::map
