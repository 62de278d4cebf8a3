#pragma once
// Applies the fleet's persistent changes to a map folder as its next version (docs/service.md, "Map
// updates"). Each change edits only the tiles it lies in: a removed change drops the tile's points inside its
// voxels and marks them free in the tile's OctoMap tree; an added one puts the returns the evidence kept
// into the PCD and marks them occupied. Edited tiles get version + 1 with new files (PCD, .bt, search
// structures and their SHA-256 in map.json); every other file is carried over unchanged (hard links), so
// unchanged tiles keep their version, checksums and search structures byte for byte. map.json gets
// map_version + 1 and one `updates` record per change (kind, voxels, tiles, boats, days, votes). The new
// folder replaces the old in one rename (io::StagingFolder): a failure leaves the map as it was.
#include <filesystem>
#include <string>
#include <vector>

#include "server/map_store/map_tile.hpp"
#include "server/map_update/change_evidence.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::map_update {

struct MapUpdateSummary {
  bool changed = false;  ///< false: no change given or none touched the map; the folder was left as it was
  long long map_version = 0;
  std::vector<map::TileId> tiles_changed, tiles_added;
  std::size_t points_added = 0, points_removed = 0;
  std::vector<map::MapUpdateRecord> records;  ///< as written into map.json
  std::vector<std::size_t> applied_changes;   ///< indices of the given changes the records are of (the others touched no tile)
};

/// `changes`: persistent ones (a pending one is refused: std::invalid_argument); voxels of `voxel_m`. The
/// edited tiles' search structures are built with `search` (the server's own settings). Throws InputError
/// naming the file when the map or one of its tiles cannot be read or verified.
MapUpdateSummary writeMapUpdate(const std::filesystem::path& map_folder, const std::vector<MapChange>& changes, double voxel_m,
                                const map_store::MapTileConfig& search = {});

}  // namespace rivermap::map_update
