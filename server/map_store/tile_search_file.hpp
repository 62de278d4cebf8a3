#pragma once
// A tile's search structures (MapTile: point index and likelihood pyramid) as a file beside its PCD,
// "tiles/<stem>.search", written when the map is built so that the server reads them instead of building
// them on the request path (a build takes 40-440 ms per tile, a read a few). Listed in map.json with its
// SHA-256 (map::TileEntry::search_sha256). The header records the tile, its geometry and every setting the
// structures were built with: a server configured otherwise, or an older format, builds them itself.
//
// Layout (native byte order, checked by a byte-order mark): "RIVMSRCH", u32 format version, u32 0x01020304,
// i32 ix, iy, f64 tile size, band min, band max, the settings (PointIndexConfig, LikelihoodGridConfig), u64
// input points, the point index, the grid (binary_codec).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "server/map_store/map_tile.hpp"

namespace rivermap::map_store {

inline constexpr std::uint32_t kTileSearchFormatVersion = 1;

/// Writes the file atomically (a temporary renamed into place); returns its SHA-256 (lowercase hex).
std::string writeTileSearchFile(const std::filesystem::path& file, const MapTile& tile, const MapTileConfig& config);

/// The tile from its stored structures; nullptr when the file was written for another tile, geometry,
/// settings or format version (the caller builds the tile from its points). Throws InputError naming the
/// file (and field) when it cannot be read, differs from `expected_sha256` (unless empty) or is malformed.
std::shared_ptr<const MapTile> readTileSearchFile(const std::filesystem::path& file, map::TileId id, const MapTileGeometry& geometry,
                                                  const MapTileConfig& config, const std::string& expected_sha256 = {});

/// One tile of a map folder with its search structures, and how they came.
struct LoadedTile {
  std::shared_ptr<const MapTile> tile;
  bool stored = false;   ///< read from the map's stored structures
  bool stale = false;    ///< the map has stored ones, made with other settings (built here instead)
  double read_s = 0.0;   ///< reading (and checking) the stored file, or the PCD
  double build_s = 0.0;  ///< building from the points (0 when stored)
};
/// The stored structures when the map has them for these settings, else built from the tile's points
/// (checked against map.json first when `verify_checksums`). Throws InputError naming a damaged file.
LoadedTile loadMapTile(const std::filesystem::path& folder, const map::TileEntry& entry, const MapTileGeometry& geometry,
                       const MapTileConfig& config, bool verify_checksums);

/// Builds the search structures of one tile from its points, writes them to `folder` / tileSearchPath(id)
/// and records the file and its SHA-256 in `entry` (the caller writes map.json afterwards).
void storeTileSearch(const std::filesystem::path& folder, map::TileEntry& entry, const std::vector<Eigen::Vector3f>& points_map,
                     const MapTileGeometry& geometry, const MapTileConfig& config);

/// storeTileSearch for every tile of a map folder (its points read and checked against map.json first),
/// then map.json rewritten with the files: `rivermap-map index`. `progress(done, total)` after each tile.
void indexMapFolder(const std::filesystem::path& folder, const MapTileConfig& config,
                    const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace rivermap::map_store
