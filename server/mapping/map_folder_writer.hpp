#pragma once
// Writes a built map as a map folder (docs/map-format.md), never leaving a half-written one under its name:
// the whole new folder is written beside it (<map>.partial-<pid>, every file atomically, map.json last) and
// then exchanged with the old one in a single rename (renameat2 RENAME_EXCHANGE). An error or a kill before
// that leaves the old map as it was. Over an existing map a tile keeps its version when both its files are
// byte-identical, gets version + 1 when either changed, and disappears when the new build has no such tile;
// the map version goes up by one when any tile was added, changed or removed. A build that changes nothing
// leaves the folder untouched.
#include <filesystem>

#include "server/mapping/map_builder.hpp"

namespace rivermap::mapping {

struct WriteSummary {
  long long map_version = 0;
  bool changed = false;  ///< false: the folder was left as it was
  std::size_t tiles_added = 0, tiles_changed = 0, tiles_unchanged = 0, tiles_removed = 0;
  std::size_t bytes = 0;  ///< of the tile files (PCD + .bt)
};

/// Throws InputError before writing anything when `folder` is a map of another projection, holds an
/// unreadable map.json, or exists as something other than a map folder (not empty, no map.json).
void checkOutputFolder(const std::filesystem::path& folder, const geo::ProjectionSpec& projection);

WriteSummary writeMapFolder(const std::filesystem::path& folder, const BuiltMap& map);

}  // namespace rivermap::mapping
