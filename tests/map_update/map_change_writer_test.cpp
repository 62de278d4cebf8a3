// The fleet's persistent changes written into a map folder of the box river as its next version: the
// changed tiles' points, trees and search files, their versions and the provenance in map.json; nothing
// written for one boat's pass or a damaged tile; unchanged tiles byte for byte and still loaded in a server's
// tile store after its reload; and the server's monitor applying the changes itself.
#include <gtest/gtest.h>
#include <unistd.h>
#include <octomap/OcTree.h>

#include <array>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <sstream>

#include "server/map_store/tile_store.hpp"
#include "server/map_update/change_monitor.hpp"
#include "server/map_update/map_change_writer.hpp"
#include "server/mapping/map_folder_writer.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/file_lock.hpp"
#include "shared/map/map_folder.hpp"
#include "tests/map_update/box_river.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::map_update {
namespace {

using namespace test;  // the box river
using rivermap::test::filesOf;

constexpr double kTileSize_m = 50.0;
constexpr double kVoxel_m = 0.5;
constexpr double kDay_s = 86400.0;
const double kFirstDay_s = 19599 * kDay_s;  // 2023-08-30
const std::vector<Box> kAsBuilt{kNorthWall, kSouthWall, kMooredBoat};
const std::vector<Box> kChanged{kNorthWall, kSouthWall, kPontoon};  // the boat gone, the pontoon built

/// The as-built river as a map folder: each tile's points (scans every 2 m) and a tree marking them occupied.
mapping::BuiltMap builtRiver() {
  std::map<map::TileId, std::vector<Eigen::Vector3f>> points;
  for (double x = -50.0; x <= 50.0; x += 2.0) {
    const Eigen::Isometry3d T = poseAt(x);
    for (const auto& p : scanOf(kAsBuilt, T)) {
      const Eigen::Vector3f p_map = (T * p.cast<double>()).cast<float>();
      points[map::tileOf(p_map.x(), p_map.y(), kTileSize_m)].push_back(p_map);
    }
  }
  mapping::BuiltMap built;
  built.projection.kind = geo::ProjectionKind::kLocalEnu;
  built.projection.origin = {35.684, 139.774, 38.0};
  built.tile_size_m = kTileSize_m;
  built.voxel_size_m = 0.1;
  built.band = {1.5, 2.5, -1.0, 4.0};
  built.settings.lidar = "vlp32c";
  built.settings.max_range_m = 80.0;
  built.settings.octree_resolution_m = 0.2;
  built.settings.octree_max_range_m = 40.0;
  built.settings.free_probability = 0.3;
  for (auto& [id, tile_points] : points) {
    mapping::BuiltTile tile;
    tile.id = id;
    tile.points = tile_points;
    octomap::OcTree tree(0.2);
    const Eigen::Vector2d low = map::tileLowerLeft_m(id, kTileSize_m);
    for (const auto& p : tile_points)
      tree.setNodeValue(octomap::point3d(static_cast<float>(p.x() - low.x()), static_cast<float>(p.y() - low.y()), p.z()),
                        tree.getClampingThresMaxLog());
    std::ostringstream bt;
    tree.writeBinary(bt);
    tile.bt = bt.str();
    built.tiles.push_back(std::move(tile));
  }
  return built;
}

std::size_t pointsIn(const std::vector<Eigen::Vector3f>& points, const Box& box, double grow_m = 0.0) {
  std::size_t n = 0;
  for (const auto& p : points)
    n += (p.cast<double>().array() >= box.min_m.array() - grow_m).all() && (p.cast<double>().array() <= box.max_m.array() + grow_m).all();
  return n;
}

/// The tile's tree and its occupancy at p (map frame): +1 occupied, -1 free, 0 unknown.
struct TileTree {
  TileTree(const std::filesystem::path& folder, const map::TileEntry& tile)
      : tree(0.1), low(map::tileLowerLeft_m(tile.id, kTileSize_m)) {
    EXPECT_TRUE(tree.readBinary((folder / tile.bt).string()));
  }
  int at(const Eigen::Vector3d& p) const {
    // In float, as the tile's trees are written (a point on a cell's face falls in the same cell).
    const octomap::OcTreeNode* node = tree.search(
        octomap::point3d(static_cast<float>(p.x() - low.x()), static_cast<float>(p.y() - low.y()), static_cast<float>(p.z())));
    return node == nullptr ? 0 : tree.isNodeOccupied(node) ? 1 : -1;
  }
  octomap::OcTree tree;
  Eigen::Vector2d low;
};

class map_update_MapChangeWriter : public rivermap::test::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    folder_ = path("map");
    mapping::writeMapFolder(folder_, builtRiver());
    for (const auto& tile : map::readMapFolder(folder_).tiles) evidence_.addMapPoints(map::readTilePoints(folder_, tile));
  }
  void sail(const std::vector<Box>& river, const std::string& boat, int day) {
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Isometry3d T = poseAt(-40.0 + 4.0 * i, 0.1);
      const auto points = scanOf(river, T);
      ASSERT_TRUE(evidence_.observe({boat, kFirstDay_s + day * kDay_s + 10.0 * i, T, &points}).used);
    }
  }
  std::vector<MapChange> persistent() const {
    std::vector<MapChange> out;
    for (auto& c : evidence_.changes())
      if (c.persistent) out.push_back(c);
    return out;
  }
  std::filesystem::path folder_;
  // The box river has no water: without this the wall the boat hid, new below the sensor, is taken for the
  // water and the boat's side up to 0.5 m stays (measured: 473 points).
  ChangeEvidence evidence_{[] {
    ChangeEvidenceConfig c;
    c.min_water_returns = 1000000;
    return c;
  }()};
};

TEST_F(map_update_MapChangeWriter, ThreeBoatsOnTwoDaysBecomeTheNextTileVersionsWithTheirProvenance) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day);
  const auto changes = persistent();
  ASSERT_EQ(changes.size(), 3u) << "the pontoon, the boat gone and the wall it hid";
  const map::MapManifest before = map::readMapFolder(folder_);
  const auto boat_tile_before = map::readTilePoints(folder_, *before.findTile({0, 0}));
  const auto pontoon_tile_before = map::readTilePoints(folder_, *before.findTile({-1, -1}));

  const MapUpdateSummary summary = writeMapUpdate(folder_.string() + "/", changes, kVoxel_m);  // staged beside "map/"
  EXPECT_TRUE(summary.changed);
  EXPECT_EQ(summary.applied_changes, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(summary.map_version, 2);
  const map::MapManifest after = map::readMapFolder(folder_);
  EXPECT_EQ(after.map_version, 2);
  ASSERT_EQ(after.tiles.size(), before.tiles.size());
  for (const auto& tile : after.tiles) {
    EXPECT_NO_THROW(map::verifyTile(folder_, tile));
    const map::TileEntry& old = *before.findTile(tile.id);
    const bool edited = tile.id == map::TileId{0, 0} || tile.id == map::TileId{-1, -1};
    EXPECT_EQ(tile.version, edited ? 2 : 1) << map::tileStem(tile.id);
    EXPECT_EQ(tile.pcd_sha256 == old.pcd_sha256, !edited) << map::tileStem(tile.id);
    EXPECT_EQ(tile.search_sha256 == old.search_sha256, !edited) << map::tileStem(tile.id);
    EXPECT_EQ(tile.bt_sha256 == old.bt_sha256, !edited) << map::tileStem(tile.id);
  }
  // The pontoon's faces are in tile (-1, -1); the moored boat's are gone from (0, 0), the wall it hid is there.
  const auto pontoon_tile = map::readTilePoints(folder_, *after.findTile({-1, -1}));
  EXPECT_GE(pointsIn(pontoon_tile, kPontoon, 0.05), 150u);
  const auto boat_tile = map::readTilePoints(folder_, *after.findTile({0, 0}));
  EXPECT_GE(pointsIn(boat_tile, kWallBehindTheBoat, 0.05), 100u);
  // The boat's side towards the channel goes (measured: 3221 points, 20 left); of its roof, which this scanner's
  // rings cross at a grazing -3 deg, 276 of 480 are left (why those were not seen free was not examined).
  const Box side{{5, 7.3, 0}, {15, 7.5, 1.5}}, roof{{5, 7.4, 1.45}, {15, 9.5, 1.55}};
  EXPECT_GT(pointsIn(boat_tile_before, side), 3000u);
  EXPECT_LE(pointsIn(boat_tile, side), 40u);
  EXPECT_LE(pointsIn(boat_tile, roof), pointsIn(boat_tile_before, roof) * 65 / 100);
  const TileTree pontoon_tree(folder_, *after.findTile({-1, -1}));
  std::set<std::array<float, 3>> old_points;
  for (const auto& p : pontoon_tile_before) old_points.insert({p.x(), p.y(), p.z()});
  std::size_t added = 0, occupied = 0;
  for (const auto& p : pontoon_tile)
    if (!old_points.count({p.x(), p.y(), p.z()})) ++added, occupied += pontoon_tree.at(p.cast<double>()) == 1;
  EXPECT_EQ(added, pontoon_tile.size() - pontoon_tile_before.size());
  EXPECT_EQ(occupied, added) << "the added points are occupied in the tree";
  EXPECT_EQ(TileTree(folder_, *after.findTile({0, 0})).at({10.0, 7.45, 0.75}), -1) << "where the boat's side was";

  ASSERT_EQ(after.updates.size(), 3u);
  for (const auto& record : after.updates) {
    EXPECT_EQ(record.map_version, 2);
    EXPECT_EQ(record.boats, (std::vector<std::string>{"boat-1", "boat-2", "boat-3"}));
    EXPECT_EQ(record.days, (std::vector<std::string>{"2023-08-30", "2023-08-31"}));
    EXPECT_GT(record.votes_changed, record.votes_same);
    EXPECT_EQ(record.first_seen_utc.substr(0, 10), "2023-08-30");
    EXPECT_EQ(record.points_added > 0, record.kind == "added") << record.kind;
    EXPECT_EQ(record.points_removed > 0, record.kind == "removed") << record.kind;
  }
  EXPECT_FALSE(std::filesystem::exists(folder_.string() + ".partial-" + std::to_string(::getpid())));
}

TEST_F(map_update_MapChangeWriter, OneBoatsPassWritesNothing) {
  sail(kChanged, "boat-1", 0);
  ASSERT_TRUE(persistent().empty());
  ASSERT_FALSE(evidence_.changes().empty()) << "pending: seen, not yet persistent";
  const auto files = filesOf(folder_);
  const MapUpdateSummary summary = writeMapUpdate(folder_, persistent(), kVoxel_m);
  EXPECT_FALSE(summary.changed);
  EXPECT_EQ(summary.map_version, 1);
  EXPECT_EQ(filesOf(folder_), files);
  EXPECT_THROW(writeMapUpdate(folder_, evidence_.changes(), kVoxel_m), std::invalid_argument) << "a pending change";
  EXPECT_EQ(filesOf(folder_), files);
}

TEST_F(map_update_MapChangeWriter, ADamagedTileLeavesTheMapAsItWas) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day);
  const auto pcd = folder_ / map::tilePcdPath({0, 0});
  std::string bytes = io::readFile(pcd);
  bytes[bytes.size() / 2] ^= 0x40;
  io::writeFileAtomically(pcd, bytes);
  const auto files = filesOf(folder_);
  const std::string error = rivermap::test::errorOf([&] { writeMapUpdate(folder_, persistent(), kVoxel_m); });
  EXPECT_NE(error.find("tile_0_0.pcd"), std::string::npos) << error;
  EXPECT_NE(error.find("checksum"), std::string::npos) << error;
  EXPECT_EQ(filesOf(folder_), files);
  EXPECT_EQ(map::readMapFolder(folder_).map_version, 1);
}

// A map folder another writer holds (rivermap-map build, a second server) is left alone, the holder named;
// the changes go in once it is free.
TEST_F(map_update_MapChangeWriter, AMapFolderInUseIsNamedAndLeftAsItWas) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day);
  const auto files = filesOf(folder_);
  {
    const io::FileLock builder(io::folderLockFile(folder_), "map folder (a build)");
    const std::string error = rivermap::test::errorOf([&] { writeMapUpdate(folder_, persistent(), kVoxel_m); });
    EXPECT_NE(error.find("is in use by pid " + std::to_string(::getpid())), std::string::npos) << error;
    EXPECT_NE(error.find(io::folderLockFile(folder_).string()), std::string::npos) << error;
    EXPECT_EQ(filesOf(folder_), files);
    EXPECT_EQ(map::readMapFolder(folder_).map_version, 1);
  }
  EXPECT_TRUE(writeMapUpdate(folder_, persistent(), kVoxel_m).changed);
  EXPECT_EQ(map::readMapFolder(folder_).map_version, 2);
}

TEST_F(map_update_MapChangeWriter, UnchangedTilesStayLoadedAcrossTheStoresReload) {
  map_store::TileStore store(folder_, {});
  const auto unchanged = store.tile({1, 0});
  const auto changed = store.tile({0, 0});
  ASSERT_TRUE(unchanged && changed);
  const auto old_manifest = store.manifest();
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day);
  ASSERT_TRUE(writeMapUpdate(folder_, persistent(), kVoxel_m).changed);
  EXPECT_EQ(store.reload(), 1u) << "tile (0, 0) only";
  EXPECT_EQ(store.manifest()->map_version, 2);
  EXPECT_EQ(old_manifest->map_version, 1) << "a snapshot taken before stays as it was";
  EXPECT_EQ(store.tile({1, 0}), unchanged) << "the same search structures: its answers cannot change";
  const auto reread = store.tile({0, 0});
  ASSERT_TRUE(reread);
  EXPECT_NE(reread, changed);
  EXPECT_LT(reread->inputPoints(), changed->inputPoints()) << "the boat's points are gone";
  EXPECT_EQ(store.stats().failures, 0u);
}

// The monitor applies once the persistent voxels have been quiet for apply_after_quiet_s, and at stop.
TEST_F(map_update_MapChangeWriter, TheMonitorAppliesOnceNoVoxelTurnsPersistentAnyMore) {
  ChangeMonitorConfig config;
  config.judge_additions_by_free_space = false;
  config.queue_capacity = 1000;
  config.write_period_s = 0.1;
  config.apply_after_quiet_s = 0.5;
  ChangeMonitor monitor(
      config, kTileSize_m, 1,
      [this](map::TileId id) {
        const auto current = map::readMapFolder(folder_);
        const map::TileEntry* entry = current.findTile(id);
        return entry ? MapTileFiles{map::readTilePoints(folder_, *entry), folder_ / entry->bt} : MapTileFiles{};
      },
      [this](const std::vector<MapChange>& changes) { return writeMapUpdate(folder_, changes, kVoxel_m); });
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"})
      for (int i = 0; i <= 20; ++i) {
        const Eigen::Isometry3d T = poseAt(-40.0 + 4.0 * i, 0.1);
        std::vector<Eigen::Vector3d> points;
        for (const auto& p : scanOf(kChanged, T)) points.push_back(p.cast<double>());
        ASSERT_TRUE(monitor.offer(boat, kFirstDay_s + day * kDay_s + 10.0 * i, T, points));
      }
  monitor.drain();
  for (int i = 0; i < 100 && monitor.stats().map_version == 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(monitor.stats().map_version, 2) << "one version: with no quiet time (0 s) they went in over two or more";
  EXPECT_EQ(monitor.stats().changes_applied, 3u);
  EXPECT_EQ(map::readMapFolder(folder_).updates.size(), 3u);
}

// A long period here: the changes are applied whole at stop.
TEST_F(map_update_MapChangeWriter, TheMonitorAppliesPersistentChangesAndThenSeesTheRiverUnchanged) {
  ChangeMonitorConfig config;
  config.judge_additions_by_free_space = false;  // the test's trees hold the points only, no free space
  config.queue_capacity = 1000;
  config.write_period_s = 3600.0;
  config.changes_file = path("map_changes.json");
  const TileFilesLoader loader = [this](map::TileId id) {
    const auto current = map::readMapFolder(folder_);
    const map::TileEntry* entry = current.findTile(id);
    return entry ? MapTileFiles{map::readTilePoints(folder_, *entry), folder_ / entry->bt} : MapTileFiles{};
  };
  const MapUpdater updater = [this](const std::vector<MapChange>& changes) { return writeMapUpdate(folder_, changes, kVoxel_m); };
  const auto offerPass = [&](ChangeMonitor& monitor, const std::string& boat, int day) {
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Isometry3d T = poseAt(-40.0 + 4.0 * i, 0.1);
      std::vector<Eigen::Vector3d> points;
      for (const auto& p : scanOf(kChanged, T)) points.push_back(p.cast<double>());
      ASSERT_TRUE(monitor.offer(boat, kFirstDay_s + day * kDay_s + 10.0 * i, T, points));
    }
  };
  {
    ChangeMonitor monitor(config, kTileSize_m, 1, loader, updater);
    for (int day = 0; day < 2; ++day)
      for (const char* boat : {"boat-1", "boat-2", "boat-3"}) offerPass(monitor, boat, day);
    monitor.drain();
    EXPECT_EQ(monitor.stats().map_version, 1) << "nothing applied before the period or the stop";
  }
  const map::MapManifest updated = map::readMapFolder(folder_);
  EXPECT_EQ(updated.map_version, 2);
  EXPECT_EQ(updated.updates.size(), 3u);
  const auto list = nlohmann::json::parse(io::readFile(config.changes_file));
  EXPECT_EQ(list.at("map_version"), 2);
  EXPECT_TRUE(list.at("changes").empty()) << "applied: spent";

  // Two more days of the same river, after a restart on the new version: nothing changed or pending.
  ChangeMonitor monitor(config, kTileSize_m, updated.map_version, loader, updater);
  EXPECT_TRUE(monitor.stats().resumed);
  for (int day = 2; day < 4; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) offerPass(monitor, boat, day);
  monitor.drain();
  EXPECT_EQ(monitor.stats().used, 126u);
  const auto changes = monitor.changes();
  EXPECT_TRUE(changes.empty()) << changes.size() << " changes, the first of " << (changes.empty() ? 0 : changes[0].voxels.size()) << " voxels";
  EXPECT_EQ(map::readMapFolder(folder_).map_version, 2);
}

}  // namespace
}  // namespace rivermap::map_update
