#include "server/mapping/map_folder_writer.hpp"

#include <algorithm>
#include <ctime>
#include <optional>

#include "server/map_store/tile_files.hpp"
#include "server/map_store/tile_search_file.hpp"
#include "server/mapping/projection_match.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/file_lock.hpp"
#include "shared/io/folder_exchange.hpp"
#include "shared/map/autoware_metadata.hpp"
#include "shared/map/map_folder.hpp"

namespace rivermap::mapping {

namespace fs = std::filesystem;

namespace {

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

/// The old manifest when `folder` is a map; nullopt when it does not exist or is an empty directory.
std::optional<map::MapManifest> existingMap(const fs::path& folder) {
  if (!fs::exists(folder)) return std::nullopt;
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": exists and is not a folder; refusing to replace it with a map");
  if (fs::exists(folder / map::kManifestFile)) return map::readMapFolder(folder);
  if (!fs::is_empty(folder))
    throw InputError(folder.string() + ": exists, is not empty and has no " + map::kManifestFile +
                     ": not a map folder; refusing to replace it (choose another output folder)");
  return std::nullopt;
}

}  // namespace

void checkOutputFolder(const fs::path& folder, const geo::ProjectionSpec& projection) {
  const auto old = existingMap(folder);
  if (old && !sameProjection(old->projection, projection))
    throw InputError((folder / map::kManifestFile).string() + ": the map is in another frame (" +
                     describeProjection(old->projection) + ") than the passes (" + describeProjection(projection) +
                     "); refusing to rebuild it: write the new map to another folder");
}

WriteSummary writeMapFolder(const fs::path& folder_in, const BuiltMap& built) {
  const fs::path folder = fs::absolute(folder_in).lexically_normal();
  const fs::path target = folder.has_filename() ? folder : folder.parent_path();  // "map/" -> "map"
  checkOutputFolder(target, built.projection);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const io::FileLock lock(io::folderLockFile(target), "map folder " + target.string());  // a server's update waits for the next period
  const auto old = existingMap(target);
  io::StagingFolder staging(target);
  fs::create_directories(staging.path() / map::kTilesFolder);

  map::MapManifest manifest;
  manifest.built_utc = utcNow();
  manifest.projection = built.projection;
  manifest.tile_size_m = built.tile_size_m;
  manifest.voxel_size_m = built.voxel_size_m;
  manifest.band = built.band;
  manifest.build = built.settings;
  manifest.passes = built.passes;
  WriteSummary summary;
  std::vector<map::TileId> ids;
  const map_store::MapTileGeometry geometry = map_store::tileGeometryOf(manifest);
  const map_store::MapTileConfig search_config;  // the server's defaults; a server set otherwise builds its own
  for (const auto& tile : built.tiles) {
    map::TileEntry entry;
    entry.id = tile.id;
    map_store::writeTileFiles(staging.path(), entry, tile.points, tile.bt, geometry, search_config);  // with the relocalizer's structures
    summary.bytes += fs::file_size(staging.path() / entry.pcd) + tile.bt.size() + fs::file_size(staging.path() / entry.search);
    const map::TileEntry* before = old ? old->findTile(tile.id) : nullptr;
    if (!before) {
      entry.version = 1;
      ++summary.tiles_added;
    } else if (before->pcd_sha256 == entry.pcd_sha256 && before->bt_sha256 == entry.bt_sha256) {
      entry.version = before->version;
      ++summary.tiles_unchanged;
    } else {
      entry.version = before->version + 1;
      ++summary.tiles_changed;
    }
    ids.push_back(tile.id);
    manifest.tiles.push_back(std::move(entry));
  }
  if (old)
    for (const auto& tile : old->tiles)
      if (!manifest.findTile(tile.id)) ++summary.tiles_removed;
  summary.changed = !old || summary.tiles_added + summary.tiles_changed + summary.tiles_removed > 0 ||
                    old->tile_size_m != manifest.tile_size_m;
  if (!summary.changed) {
    summary.map_version = old->map_version;
    // The staging folder goes; the map stays byte for byte as it was, unless it was built before tiles
    // carried their search structures: those are added in place (same version: the tiles did not change).
    const bool unindexed = std::any_of(old->tiles.begin(), old->tiles.end(), [](const map::TileEntry& t) { return t.search.empty(); });
    if (unindexed) map_store::indexMapFolder(target, search_config);
    return summary;
  }
  manifest.map_version = old ? old->map_version + 1 : 1;
  summary.map_version = manifest.map_version;
  map::writeAutowareMetadata(staging.path() / map::kAutowareMetadataFile, ids, manifest.tile_size_m);
  map::writeMapManifest(staging.path() / map::kManifestFile, manifest);  // last: a folder with map.json is complete

  staging.replace(target);  // staging now holds the old map, removed when it goes
  return summary;
}

}  // namespace rivermap::mapping
