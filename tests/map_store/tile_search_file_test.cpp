// A tile's stored search structures (tiles/*.search, server/map_store/tile_search_file): what is read back
// answers every query as the structures built from the points do; other settings or another tile are
// not used (nullptr: the caller builds); a cut, altered or foreign file is refused naming the file and
// field; the tile store reads them instead of building; `indexMapFolder` lists them in map.json.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <random>

#include "server/map_store/tile_search_file.hpp"
#include "server/map_store/tile_store.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"
#include "tests/support/synthetic_map.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::map_store {
namespace {

class TileSearchFileFixture : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    manifest_ = test::writeSyntheticMap(path("map"));
    geometry_ = tileGeometryOf(manifest_);
    entry_ = manifest_.tiles.front();
    points_ = map::readTilePoints(path("map"), entry_);
  }
  std::filesystem::path file() const { return path("map") / map::tileSearchPath(entry_.id); }
  void writeFileBytes(const std::string& bytes) { io::writeFileAtomically(file(), bytes); }

  map::MapManifest manifest_;
  MapTileGeometry geometry_;
  map::TileEntry entry_;
  std::vector<Eigen::Vector3f> points_;
  MapTileConfig config_;
};

using map_store_tile_search_file = TileSearchFileFixture;

void expectSameAnswers(const MapTile& built, const MapTile& read, const std::vector<Eigen::Vector3f>& points) {
  EXPECT_EQ(read.id(), built.id());
  EXPECT_EQ(read.inputPoints(), built.inputPoints());
  EXPECT_EQ(read.points().pointCount(), built.points().pointCount());
  EXPECT_EQ(read.points().planarCount(), built.points().planarCount());
  EXPECT_EQ(read.points().voxelCount(), built.points().voxelCount());
  EXPECT_EQ(read.memoryBytes(), built.memoryBytes());
  std::mt19937 rng(7);
  std::normal_distribution<float> offset(0.0f, 0.3f);
  std::size_t answered = 0;
  for (std::size_t i = 0; i < points.size(); i += 7) {
    const Eigen::Vector3f q = points[i] + Eigen::Vector3f(offset(rng), offset(rng), offset(rng));
    const double inverse = 1.0 / built.points().voxelSize_m();
    const std::int64_t voxel[3] = {static_cast<std::int64_t>(std::floor(q.x() * inverse)), static_cast<std::int64_t>(std::floor(q.y() * inverse)),
                                   static_cast<std::int64_t>(std::floor(q.z() * inverse))};
    float built_d2 = 1e9f, read_d2 = 1e9f;
    registration::MapNeighbor a, b;
    const bool found = built.points().nearestInVoxel(q, voxel, built_d2, a);
    ASSERT_EQ(read.points().nearestInVoxel(q, voxel, read_d2, b), found);
    if (!found) continue;
    ++answered;
    EXPECT_EQ(read_d2, built_d2);
    EXPECT_EQ(b.point, a.point);
    EXPECT_EQ(b.normal, a.normal);
  }
  EXPECT_GT(answered, points.size() / 20);
  ASSERT_EQ(read.grid().levels(), built.grid().levels());
  for (int level = 0; level < built.grid().levels(); ++level)
    for (std::int64_t c = -20; c < 300; c += 3) EXPECT_EQ(read.grid().at(level, c, c / 2), built.grid().at(level, c, c / 2)) << level << " " << c;
}

TEST_F(map_store_tile_search_file, WhatIsReadBackAnswersAsTheBuiltStructures) {
  const MapTile built(entry_.id, points_, geometry_, config_);
  writeTileSearchFile(file(), built, config_);
  const auto read = readTileSearchFile(file(), entry_.id, geometry_, config_, map::sha256FileHex(file()));
  ASSERT_NE(read, nullptr);
  expectSameAnswers(built, *read, points_);
}

TEST_F(map_store_tile_search_file, OtherSettingsOrAnotherTileAreNotUsed) {
  writeTileSearchFile(file(), MapTile(entry_.id, points_, geometry_, config_), config_);
  MapTileConfig coarser = config_;
  coarser.grid.resolution_m = 0.4;
  EXPECT_EQ(readTileSearchFile(file(), entry_.id, geometry_, coarser), nullptr);
  MapTileConfig wider = config_;
  wider.points.normal_radius_m = 0.6;
  EXPECT_EQ(readTileSearchFile(file(), entry_.id, geometry_, wider), nullptr);
  MapTileGeometry higher = geometry_;
  higher.band_max_z_m += 0.5;
  EXPECT_EQ(readTileSearchFile(file(), entry_.id, higher, config_), nullptr);
  EXPECT_EQ(readTileSearchFile(file(), map::TileId{entry_.id.ix + 1, entry_.id.iy}, geometry_, config_), nullptr);
  EXPECT_NE(readTileSearchFile(file(), entry_.id, geometry_, config_), nullptr);
}

TEST_F(map_store_tile_search_file, ACutAlteredOrForeignFileIsRefusedNamingIt) {
  writeTileSearchFile(file(), MapTile(entry_.id, points_, geometry_, config_), config_);
  const std::string good = io::readFile(file());
  const std::string sha = map::sha256Hex(good);
  const auto refusal = [&](const std::string& expected_sha) {
    try {
      readTileSearchFile(file(), entry_.id, geometry_, config_, expected_sha);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // Cut short in the points: named, with the field.
  writeFileBytes(good.substr(0, good.size() / 2));
  std::string message = refusal("");
  EXPECT_NE(message.find(file().string()), std::string::npos) << message;
  EXPECT_NE(message.find("cut short"), std::string::npos) << message;
  // One byte changed: the checksum says so.
  std::string altered = good;
  altered[altered.size() / 2] = static_cast<char>(altered[altered.size() / 2] ^ 0x5A);
  writeFileBytes(altered);
  message = refusal(sha);
  EXPECT_NE(message.find("checksum mismatch"), std::string::npos) << message;
  EXPECT_NE(message.find(sha), std::string::npos) << message;
  // A column pointing past the cells (no checksum asked): refused by the structure checks. The first
  // column's depth sits after the header (124 bytes), the index's scalars (57) and the column count (8).
  std::string deep = good;
  const std::uint32_t depth = 0xFFFFFFF0u;
  std::memcpy(&deep[124 + 57 + 8 + 4], &depth, sizeof depth);
  writeFileBytes(deep);
  message = refusal("");
  EXPECT_NE(message.find("field points.columns points past the cells"), std::string::npos) << message;
  // Not a search file at all.
  writeFileBytes("NOTMAGIC" + good.substr(8));
  message = refusal("");
  EXPECT_NE(message.find("field magic"), std::string::npos) << message;
  // Extra bytes after the grid.
  writeFileBytes(good + "x");
  message = refusal("");
  EXPECT_NE(message.find("unexpected bytes"), std::string::npos) << message;
  // Every cut of the header and the first structures is refused, never read out of bounds (ASan builds).
  for (std::size_t cut = 0; cut < std::min<std::size_t>(good.size(), 400); cut += 13) {
    writeFileBytes(good.substr(0, cut));
    EXPECT_NE(refusal(""), "accepted") << cut;
  }
}

TEST_F(map_store_tile_search_file, TheTileStoreReadsStoredStructuresAndBuildsWithoutThem) {
  {
    TileStore plain(path("map"), {});
    ASSERT_NE(plain.tile(entry_.id), nullptr);
    EXPECT_EQ(plain.stats().search_built, 1u);
    EXPECT_EQ(plain.stats().search_read, 0u);
  }
  std::size_t progress_calls = 0;
  indexMapFolder(path("map"), config_, [&](std::size_t, std::size_t) { ++progress_calls; });
  EXPECT_EQ(progress_calls, manifest_.tiles.size());
  const map::MapManifest indexed = map::readMapFolder(path("map"));
  for (const auto& tile : indexed.tiles) {
    EXPECT_EQ(tile.search, map::tileSearchPath(tile.id));
    EXPECT_EQ(tile.search_sha256, map::sha256FileHex(path("map") / tile.search));
    EXPECT_EQ(tile.version, manifest_.findTile(tile.id)->version);  // the tile itself did not change
  }
  TileStore store(path("map"), {});
  for (const auto& tile : indexed.tiles) ASSERT_NE(store.tile(tile.id), nullptr);
  EXPECT_EQ(store.stats().search_read, indexed.tiles.size());
  EXPECT_EQ(store.stats().search_built, 0u);
  expectSameAnswers(MapTile(entry_.id, points_, geometry_, config_), *store.tile(entry_.id), points_);
  // A server with other settings builds its own.
  TileStoreConfig other;
  other.tile.grid.sigma_m = 0.3;
  TileStore rebuilt(path("map"), other);
  ASSERT_NE(rebuilt.tile(entry_.id), nullptr);
  EXPECT_EQ(rebuilt.stats().search_stale, 1u);
  EXPECT_EQ(rebuilt.stats().search_built, 1u);
  // A damaged stored file: the tile is refused naming it (as a damaged PCD is), its neighbours still load.
  {
    std::fstream damage(path("map") / indexed.tiles.front().search, std::ios::in | std::ios::out | std::ios::binary);
    damage.seekp(100);
    damage.put('\x7f');
  }
  TileStore damaged(path("map"), {});
  EXPECT_THROW(damaged.tile(indexed.tiles.front().id), InputError);
  EXPECT_NE(damaged.tile(indexed.tiles.back().id), nullptr);
}

}  // namespace
}  // namespace rivermap::map_store
