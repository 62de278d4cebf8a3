#include "server/map_update/map_change_writer.hpp"

#include <octomap/OcTree.h>

#include <ctime>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "server/map_store/tile_files.hpp"
#include "server/map_update/change_list_json.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/file_lock.hpp"
#include "shared/io/folder_exchange.hpp"
#include "shared/map/autoware_metadata.hpp"
#include "shared/map/map_folder.hpp"

namespace rivermap::map_update {

namespace fs = std::filesystem;

namespace {

/// One tile being edited: its points and its occupancy tree (tile frame).
struct TileEdit {
  std::vector<Eigen::Vector3f> points_m;
  std::unique_ptr<octomap::OcTree> tree;
  bool is_new = false;
};

class MapEditor {
 public:
  MapEditor(fs::path folder, const map::MapManifest& manifest, double voxel_m)
      : folder_(std::move(folder)), manifest_(manifest), voxel_m_(voxel_m) {}

  /// Drops the tiles' points in the change's voxels and marks the voxels free in their trees.
  void remove(const MapChange& change, map::MapUpdateRecord& record) {
    std::map<map::TileId, std::unordered_set<VoxelKey>> by_tile;
    for (const VoxelKey key : change.voxels) {
      const Eigen::Vector3d center = voxelCenter(unpackVoxel(key), voxel_m_);
      const map::TileId tile = map::tileOf(center.x(), center.y(), manifest_.tile_size_m);
      if (manifest_.findTile(tile)) by_tile[tile].insert(key);
    }
    for (const auto& tile_and_keys : by_tile) {
      const map::TileId id = tile_and_keys.first;
      const std::unordered_set<VoxelKey>& keys = tile_and_keys.second;  // plain: C++17 lambdas cannot capture bindings
      TileEdit& tile = edit(id);
      const std::size_t before = tile.points_m.size();
      tile.points_m.erase(std::remove_if(tile.points_m.begin(), tile.points_m.end(),
                                         [&](const Eigen::Vector3f& p) {
                                           Eigen::Vector3i v;
                                           return voxelOf(p.cast<double>(), voxel_m_, v) && keys.count(packVoxel(v));
                                         }),
                          tile.points_m.end());
      record.points_removed += before - tile.points_m.size();
      const octomap::KeySet kept_cells = cellsOf(id, tile);
      for (const VoxelKey key : keys) markVoxelFree(id, tile, unpackVoxel(key), kept_cells);
      record.tiles.push_back(id);
    }
  }

  /// Puts the change's kept returns into the tiles they fall in (a new tile where the map has none).
  void add(const MapChange& change, map::MapUpdateRecord& record) {
    std::set<map::TileId> touched;
    for (const Eigen::Vector3f& p : change.points_m) {
      const map::TileId id = map::tileOf(p.x(), p.y(), manifest_.tile_size_m);
      TileEdit& tile = edit(id);
      tile.points_m.push_back(p);
      tile.tree->setNodeValue(cellPoint(id, p), tile.tree->getClampingThresMaxLog());
      touched.insert(id);
      ++record.points_added;
    }
    record.tiles.assign(touched.begin(), touched.end());
  }

  std::map<map::TileId, TileEdit>& edits() { return edits_; }

 private:
  /// The tree cell of a point (tile frame, in float as the builder's trees are written).
  octomap::point3d cellPoint(map::TileId id, const Eigen::Vector3f& p) const {
    const Eigen::Vector2d low = map::tileLowerLeft_m(id, manifest_.tile_size_m);
    return {static_cast<float>(p.x() - low.x()), static_cast<float>(p.y() - low.y()), p.z()};
  }
  octomap::KeySet cellsOf(map::TileId id, const TileEdit& tile) const {
    octomap::KeySet cells;
    octomap::OcTreeKey key;
    for (const auto& p : tile.points_m)
      if (tile.tree->coordToKeyChecked(cellPoint(id, p), key)) cells.insert(key);
    return cells;
  }
  TileEdit& edit(map::TileId id) {
    auto found = edits_.find(id);
    if (found != edits_.end()) return found->second;
    TileEdit tile;
    tile.tree = std::make_unique<octomap::OcTree>(manifest_.build.octree_resolution_m);
    if (const map::TileEntry* entry = manifest_.findTile(id)) {
      map::verifyTile(folder_, *entry);
      tile.points_m = map::readTilePoints(folder_, *entry);
      const fs::path bt = folder_ / entry->bt;
      if (!tile.tree->readBinary(bt.string())) throw InputError(bt.string() + ": not an OctoMap binary tree (.bt)");
    } else {
      tile.is_new = true;
    }
    return edits_.emplace(id, std::move(tile)).first->second;
  }

  /// Every tree cell meeting the voxel becomes free (clamped), the fleet saw through it; but not a cell that
  /// holds one of the tile's remaining points (the cells, 0.2 m by default, do not divide the voxel: one across
  /// its face may hold a neighbour's surface).
  void markVoxelFree(map::TileId id, TileEdit& tile, const Eigen::Vector3i& voxel, const octomap::KeySet& kept_cells) {
    const Eigen::Vector2d low = map::tileLowerLeft_m(id, manifest_.tile_size_m);
    const Eigen::Vector3d min_m = voxel.cast<double>() * voxel_m_ - Eigen::Vector3d(low.x(), low.y(), 0.0);
    const double inside_m = voxel_m_ - 1e-6;
    octomap::OcTreeKey first, last;
    if (!tile.tree->coordToKeyChecked(min_m.x(), min_m.y(), min_m.z(), first) ||
        !tile.tree->coordToKeyChecked(min_m.x() + inside_m, min_m.y() + inside_m, min_m.z() + inside_m, last))
      return;
    for (unsigned x = first[0]; x <= last[0]; ++x)
      for (unsigned y = first[1]; y <= last[1]; ++y)
        for (unsigned z = first[2]; z <= last[2]; ++z) {
          const octomap::OcTreeKey key(static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y),
                                       static_cast<octomap::key_type>(z));
          if (!kept_cells.count(key)) tile.tree->setNodeValue(key, tile.tree->getClampingThresMinLog());
        }
  }

  fs::path folder_;
  const map::MapManifest& manifest_;
  double voxel_m_;
  std::map<map::TileId, TileEdit> edits_;
};

map::MapUpdateRecord recordOf(const MapChange& change, double voxel_m, long long map_version, const std::string& applied_utc) {
  map::MapUpdateRecord record;
  record.map_version = map_version;
  record.applied_utc = applied_utc;
  record.kind = toString(change.kind);
  record.voxels = change.voxels.size();
  record.voxel_m = voxel_m;
  record.min_m = change.min_m;
  record.max_m = change.max_m;
  record.boats = change.provenance.boats;
  for (const std::int64_t day : change.provenance.days) record.days.push_back(utcDate(day));
  record.first_seen_utc = utcTime(change.provenance.first_seen_s);
  record.last_seen_utc = utcTime(change.provenance.last_seen_s);
  record.votes_changed = change.provenance.voxel_votes_changed;
  record.votes_same = change.provenance.voxel_votes_same;
  return record;
}

/// The edited tile's files written into the staging folder, its entry updated.
void writeTile(const fs::path& staging, map::TileEntry& entry, TileEdit& tile, const map_store::MapTileGeometry& geometry,
               const map_store::MapTileConfig& search) {
  tile.tree->prune();
  std::ostringstream bt;
  tile.tree->writeBinary(bt);
  map_store::writeTileFiles(staging, entry, tile.points_m, bt.str(), geometry, search);
}

/// Every file of the old folder that the update does not rewrite, linked into the staging folder.
void carryOver(const fs::path& folder, const fs::path& staging, const std::set<std::string>& rewritten) {
  for (const auto& item : fs::recursive_directory_iterator(folder)) {
    const fs::path relative = fs::relative(item.path(), folder);
    if (item.is_directory()) fs::create_directories(staging / relative);
    else if (item.is_regular_file() && !rewritten.count(relative.generic_string())) io::linkOrCopyFile(item.path(), staging / relative);
  }
}

}  // namespace

MapUpdateSummary writeMapUpdate(const fs::path& map_folder, const std::vector<MapChange>& changes, double voxel_m,
                                const map_store::MapTileConfig& search) {
  const fs::path normal = fs::absolute(map_folder).lexically_normal();
  const fs::path folder = normal.has_filename() ? normal : normal.parent_path();  // "map/" -> "map": staged beside it
  const io::FileLock lock(io::folderLockFile(folder), "map folder " + folder.string());  // against a rebuild or another server
  map::MapManifest manifest = map::readMapFolder(folder);
  MapUpdateSummary summary;
  summary.map_version = manifest.map_version;
  const long long next_version = manifest.map_version + 1;
  const std::string applied_utc = utcTime(static_cast<double>(std::time(nullptr)));

  MapEditor editor(folder, manifest, voxel_m);
  std::vector<map::MapUpdateRecord> records;
  for (const MapChange& change : changes) {
    if (!change.persistent) throw std::invalid_argument("writeMapUpdate: a pending change cannot be applied");
    map::MapUpdateRecord record = recordOf(change, voxel_m, next_version, applied_utc);
    if (change.kind == ChangeKind::kRemoved) editor.remove(change, record);
    else editor.add(change, record);
    if (record.tiles.empty()) continue;  // it touched no tile: not spent, tried again
    records.push_back(std::move(record));
    summary.applied_changes.push_back(static_cast<std::size_t>(&change - changes.data()));
  }
  if (records.empty()) return summary;

  io::StagingFolder staging(folder);
  fs::create_directories(staging.path() / map::kTilesFolder);
  const map_store::MapTileGeometry geometry = map_store::tileGeometryOf(manifest);
  std::set<std::string> rewritten = {map::kManifestFile, map::kAutowareMetadataFile};
  std::vector<map::TileEntry> tiles;
  for (auto& [id, tile] : editor.edits()) {
    const map::TileEntry* old = manifest.findTile(id);
    if (old) rewritten.insert({old->pcd, old->bt, old->search});
    if (tile.points_m.empty()) continue;  // every point removed: the tile goes
    map::TileEntry entry = old ? *old : map::TileEntry{};
    entry.id = id;
    entry.version = old ? old->version + 1 : 1;
    writeTile(staging.path(), entry, tile, geometry, search);
    (old ? summary.tiles_changed : summary.tiles_added).push_back(id);
    tiles.push_back(std::move(entry));
  }
  for (const map::TileEntry& old : manifest.tiles)
    if (!editor.edits().count(old.id)) tiles.push_back(old);
  std::sort(tiles.begin(), tiles.end(), [](const map::TileEntry& a, const map::TileEntry& b) { return a.id < b.id; });
  carryOver(folder, staging.path(), rewritten);

  manifest.tiles = std::move(tiles);
  manifest.map_version = next_version;
  manifest.built_utc = applied_utc;
  manifest.updates.insert(manifest.updates.end(), records.begin(), records.end());
  std::vector<map::TileId> ids;
  for (const auto& t : manifest.tiles) ids.push_back(t.id);
  map::writeAutowareMetadata(staging.path() / map::kAutowareMetadataFile, ids, manifest.tile_size_m);
  map::writeMapManifest(staging.path() / map::kManifestFile, manifest);  // last: a folder with map.json is complete
  staging.replace(folder);

  summary.changed = true;
  summary.map_version = next_version;
  for (const auto& r : records) summary.points_added += r.points_added, summary.points_removed += r.points_removed;
  summary.records = std::move(records);
  return summary;
}

}  // namespace rivermap::map_update
