// The tile store on a map folder written by the test (tests/support/synthetic_map.hpp):
// loading on demand around a position, the LRU memory budget, refusal of a corrupt or missing tile
// (naming the file) without losing its neighbours, and concurrent readers sharing one load.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include "server/map_store/tile_store.hpp"
#include "tests/support/synthetic_map.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::map_store {
namespace {

constexpr double kTileSize = test::kSyntheticTileSize;

class TileStoreFixture : public test::TempDirTest {
 protected:
  void writeMap() { test::writeSyntheticMap(path("map")); }
  std::filesystem::path mapFolder() const { return path("map"); }
  static Eigen::Vector2d centreOf(int ix, int iy) { return {(ix + 0.5) * kTileSize, (iy + 0.5) * kTileSize}; }
};

using map_store_tile_store = TileStoreFixture;  // suites are named map_store_*

TEST_F(map_store_tile_store, LoadsOnlyTheTilesAroundAPosition) {
  writeMap();
  TileStore store(mapFolder(), {});
  EXPECT_EQ(store.stats().tiles_in_map, 6u);
  EXPECT_EQ(store.stats().tiles_loaded, 0u);  // nothing until asked
  auto tiles = store.tilesAround(centreOf(0, 0), 10.0);
  ASSERT_EQ(tiles.size(), 1u);
  EXPECT_EQ(tiles[0]->id(), (map::TileId{0, 0}));
  EXPECT_GT(tiles[0]->points().pointCount(), 0u);
  // At the corner of four tiles, a 5 m disc meets all four.
  tiles = store.tilesAround({kTileSize, kTileSize}, 5.0);
  EXPECT_EQ(tiles.size(), 4u);
  const TileStoreStats stats = store.stats();
  EXPECT_EQ(stats.loads, 4u);  // (0, 0) was loaded once
  EXPECT_EQ(stats.hits, 1u);
  EXPECT_EQ(stats.tiles_loaded, 4u);
  EXPECT_EQ(store.tile({7, 7}), nullptr);  // not in the map
  EXPECT_TRUE(store.tilesAround({-500.0, -500.0}, 20.0).empty());
}

TEST_F(map_store_tile_store, LeastRecentlyUsedTilesLeaveToKeepTheBudget) {
  writeMap();
  std::size_t tile_bytes = 0;
  {
    TileStore probe(mapFolder(), {});
    tile_bytes = probe.tile({0, 0})->memoryBytes();
  }
  TileStoreConfig config;
  config.memory_budget_bytes = tile_bytes * 5 / 2;  // room for two tiles
  TileStore store(mapFolder(), config);
  for (int iy = 0; iy < 2; ++iy)
    for (int ix = 0; ix < 3; ++ix) ASSERT_NE(store.tile({ix, iy}), nullptr);
  TileStoreStats stats = store.stats();
  EXPECT_EQ(stats.loads, 6u);
  EXPECT_EQ(stats.evictions, 4u);
  EXPECT_EQ(stats.tiles_loaded, 2u);
  EXPECT_LE(stats.memory_bytes, config.memory_budget_bytes);
  // The two most recent are still there; the first one has to be loaded again.
  store.tile({2, 1});
  store.tile({1, 1});
  EXPECT_EQ(store.stats().hits, 2u);
  store.tile({0, 0});
  EXPECT_EQ(store.stats().loads, 7u);
}

TEST_F(map_store_tile_store, AnEvictedTileStaysValidForTheReaderHoldingIt) {
  writeMap();
  TileStoreConfig config;
  config.memory_budget_bytes = 1;  // every new tile evicts the previous one
  TileStore store(mapFolder(), config);
  const auto held = store.tile({0, 0});
  const std::size_t points = held->points().pointCount();
  store.tile({1, 0});
  store.tile({2, 0});
  EXPECT_GE(store.stats().evictions, 2u);
  EXPECT_EQ(held->points().pointCount(), points);
  EXPECT_EQ(held->id(), (map::TileId{0, 0}));
}

TEST_F(map_store_tile_store, CorruptTileIsRefusedNamingTheFileAndItsNeighboursStillLoad) {
  writeMap();
  const auto corrupt = mapFolder() / map::tilePcdPath({1, 0});
  {
    std::fstream file(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(-7, std::ios::end);
    file.put('\x5a');
  }
  TileStore store(mapFolder(), {});
  const std::string error = test::errorOf([&] { store.tile({1, 0}); });
  EXPECT_CONTAINS(error, "tile_1_0.pcd");
  EXPECT_CONTAINS(error, "checksum mismatch");
  std::vector<std::string> errors;
  const auto tiles = store.tilesAround({kTileSize, 0.5 * kTileSize}, 5.0, &errors);  // meets (0, 0) and (1, 0)
  ASSERT_EQ(tiles.size(), 1u);
  EXPECT_EQ(tiles[0]->id(), (map::TileId{0, 0}));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_CONTAINS(errors[0], "tile_1_0.pcd");
  EXPECT_EQ(store.stats().failures, 2u);
  EXPECT_EQ(store.stats().tiles_loaded, 1u);  // the failed tile left nothing behind
}

TEST_F(map_store_tile_store, MissingTileFileIsNamed) {
  writeMap();
  std::filesystem::remove(mapFolder() / map::tileBtPath({2, 1}));
  TileStore store(mapFolder(), {});
  const std::string error = test::errorOf([&] { store.tile({2, 1}); });
  EXPECT_CONTAINS(error, "tile_2_1.bt");
  EXPECT_CONTAINS(error, "missing");
}

TEST_F(map_store_tile_store, MissingOrBrokenManifestIsNamed) {
  EXPECT_CONTAINS(test::errorOf([&] { TileStore(path("nowhere"), {}); }), "map.json");
  writeMap();
  writeText("map/map.json", "{\"format_version\": 1}");
  EXPECT_CONTAINS(test::errorOf([&] { TileStore(mapFolder(), {}); }), "map.json");
}

TEST_F(map_store_tile_store, ConcurrentReadersShareOneLoadPerTile) {
  writeMap();
  TileStore store(mapFolder(), {});
  std::vector<std::vector<std::shared_ptr<const MapTile>>> seen(8);
  std::vector<std::thread> readers;
  for (int r = 0; r < 8; ++r)
    readers.emplace_back([&, r] { seen[r] = store.tilesAround({1.5 * kTileSize, kTileSize}, 30.0); });
  for (auto& t : readers) t.join();
  const TileStoreStats stats = store.stats();
  EXPECT_EQ(stats.loads, 6u);  // every tile once, however many readers asked
  EXPECT_EQ(stats.hits, 8u * 6u - 6u);
  for (int r = 1; r < 8; ++r) {
    ASSERT_EQ(seen[r].size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(seen[r][i].get(), seen[0][i].get());
  }
}

}  // namespace
}  // namespace rivermap::map_store
