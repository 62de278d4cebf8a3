// Writing map folders from hand-made built maps: versions over rebuilds, removed tiles, refusals, and that a
// failed write leaves the old folder as it was.
#include <gtest/gtest.h>

#include <set>

#include "server/mapping/map_folder_writer.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/map/map_folder.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::mapping {
namespace {

using test::errorOf;
using test::filesOf;

/// A built map of `tiles` (a few points each, inside their square) in a local ENU frame.
BuiltMap builtMap(const std::vector<map::TileId>& tiles, float shift_m = 0.0f) {
  BuiltMap built;
  built.projection.kind = geo::ProjectionKind::kLocalEnu;
  built.projection.origin = {35.684, 139.774, 38.0};
  built.projection.geoid_separation_m = 36.7;
  built.tile_size_m = 50.0;
  built.voxel_size_m = 0.1;
  built.band = {1.5, 2.5, 1.5, 2.5};
  built.settings.lidar = "vlp32c";
  built.settings.max_range_m = 80.0;
  built.settings.octree_max_range_m = 40.0;
  built.settings.free_probability = 0.3;
  for (const auto id : tiles) {
    BuiltTile tile;
    tile.id = id;
    const Eigen::Vector2d low = map::tileLowerLeft_m(id, 50.0);
    for (int i = 0; i < 10; ++i)
      tile.points.emplace_back(static_cast<float>(low.x() + 1.0 + i) + shift_m, static_cast<float>(low.y() + 49.9), 2.0f);
    tile.bt = "octree of " + map::tileStem(id);
    built.tiles.push_back(tile);
  }
  return built;
}

class mapping_writer : public test::TempDirTest {
 protected:
  /// The names in the test's folder, where the map folder is written.
  std::set<std::string> entriesBeside() const {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path(""))) names.insert(e.path().filename().string());
    return names;
  }
};

TEST_F(mapping_writer, NewMapThenRebuildsVersionOnlyWhatChanged) {
  const auto folder = path("map");
  auto summary = writeMapFolder(folder, builtMap({{0, 0}, {1, 0}, {-1, 2}}));
  EXPECT_TRUE(summary.changed);
  EXPECT_EQ(summary.map_version, 1);
  EXPECT_EQ(summary.tiles_added, 3u);
  auto m = map::readMapFolder(folder);
  ASSERT_EQ(m.tiles.size(), 3u);
  for (const auto& t : m.tiles) {
    EXPECT_EQ(t.version, 1);
    EXPECT_NO_THROW(map::verifyTile(folder, t));
    EXPECT_EQ(map::readTilePoints(folder, t).size(), 10u);
  }
  EXPECT_TRUE(std::filesystem::exists(folder / map::kAutowareMetadataFile));

  // The same content: nothing is written, not even map.json.
  const auto before = filesOf(folder);
  summary = writeMapFolder(folder, builtMap({{0, 0}, {1, 0}, {-1, 2}}));
  EXPECT_FALSE(summary.changed);
  EXPECT_EQ(summary.map_version, 1);
  EXPECT_EQ(summary.tiles_unchanged, 3u);
  EXPECT_EQ(filesOf(folder), before);

  // Tile (1, 0) changes, (-1, 2) goes, (0, 1) comes: only those move.
  BuiltMap changed = builtMap({{0, 0}, {1, 0}, {0, 1}});
  changed.tiles[1].points[3].z() += 0.05f;
  summary = writeMapFolder(folder, changed);
  EXPECT_TRUE(summary.changed);
  EXPECT_EQ(summary.map_version, 2);
  EXPECT_EQ(summary.tiles_unchanged, 1u);
  EXPECT_EQ(summary.tiles_changed, 1u);
  EXPECT_EQ(summary.tiles_added, 1u);
  EXPECT_EQ(summary.tiles_removed, 1u);
  m = map::readMapFolder(folder);
  EXPECT_EQ(m.map_version, 2);
  ASSERT_EQ(m.tiles.size(), 3u);
  EXPECT_EQ(m.findTile({0, 0})->version, 1);
  EXPECT_EQ(m.findTile({1, 0})->version, 2);
  EXPECT_EQ(m.findTile({0, 1})->version, 1);
  EXPECT_EQ(m.findTile({-1, 2}), nullptr);
  EXPECT_FALSE(std::filesystem::exists(folder / map::tilePcdPath({-1, 2})));
  EXPECT_FALSE(std::filesystem::exists(folder / map::tileBtPath({-1, 2})));
  EXPECT_EQ(io::readFile(folder / map::tilePcdPath({0, 0})), before.at(map::tilePcdPath({0, 0})));
  // Only the map folder and its lock file are left beside it: no partial or old copy.
  EXPECT_EQ(entriesBeside(), (std::set<std::string>{"map", "map.lock"}));
}

TEST_F(mapping_writer, RefusesAnotherProjectionAndForeignFolders) {
  const auto folder = path("map");
  writeMapFolder(folder, builtMap({{0, 0}}));
  const auto before = filesOf(folder);
  BuiltMap other = builtMap({{0, 0}});
  other.projection.origin.latitude_deg += 0.001;
  const std::string error = errorOf([&] { writeMapFolder(folder, other); });
  EXPECT_CONTAINS(error, "map.json: the map is in another frame");
  EXPECT_CONTAINS(error, "refusing to rebuild");
  EXPECT_EQ(filesOf(folder), before);

  std::filesystem::create_directories(path("notes"));
  writeText("notes/readme.txt", "not a map");
  EXPECT_CONTAINS(errorOf([&] { writeMapFolder(path("notes"), builtMap({{0, 0}})); }), "not a map folder");
  EXPECT_EQ(io::readFile(path("notes/readme.txt")), "not a map");
  writeText("file", "x");
  EXPECT_CONTAINS(errorOf([&] { writeMapFolder(path("file"), builtMap({{0, 0}})); }), "is not a folder");
  std::filesystem::create_directories(path("empty"));
  EXPECT_NO_THROW(writeMapFolder(path("empty"), builtMap({{0, 0}})));
}

TEST_F(mapping_writer, AFailedWriteLeavesTheOldMap) {
  const auto folder = path("map");
  writeMapFolder(folder, builtMap({{0, 0}, {1, 0}}));
  const auto before = filesOf(folder);
  // A tile whose points leave its square cannot be described: the manifest reader would refuse it, so the
  // writer fails before the exchange (Autoware needs integer corners: tile size 12.5 m is refused as well).
  BuiltMap bad = builtMap({{0, 0}, {1, 0}});
  bad.tile_size_m = 12.5;
  EXPECT_NE(errorOf([&] { writeMapFolder(folder, bad); }), "(no InputError)");
  EXPECT_EQ(filesOf(folder), before);
  EXPECT_EQ(entriesBeside(), (std::set<std::string>{"map", "map.lock"})) << "the partial folder was not removed";
}

}  // namespace
}  // namespace rivermap::mapping
