// The server's prefetcher (server/service/tile_prefetcher) on a real tile store and its own thread: a
// boat's two priors give its course, and the tiles ahead along it are loaded before any request asks;
// a boat seen once, or after a long silence, gets only the tiles around it; lookahead 0 loads nothing.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "server/service/tile_prefetcher.hpp"
#include "tests/support/synthetic_map.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::service {
namespace {

constexpr double kTile = test::kSyntheticTileSize;

class TilePrefetcherFixture : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    test::writeSyntheticMap(path("map"), 6, 1);  // tiles (0..5, 0) along x
  }
  /// Waits (at most 10 s) until the prefetcher has walked everything it was given.
  static void waitUntilIdle(const TilePrefetcher& prefetcher) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!prefetcher.idle() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(prefetcher.idle());
  }
  static TilePrefetchConfig shortReach() {
    TilePrefetchConfig config;
    config.reach_m = 10.0;  // tiles within 10 m of the track
    config.lookahead_s = 30.0;
    return config;
  }
};

using service_tile_prefetcher = TilePrefetcherFixture;

TEST_F(service_tile_prefetcher, TheTilesAheadAlongTheCourseAreLoadedBeforeTheyAreAsked) {
  map_store::TileStore store(path("map"), {});
  TilePrefetcher prefetcher(store, shortReach());
  const double y = 0.5 * kTile;
  prefetcher.observe("boat-1", 100.0, {10.0, y});
  waitUntilIdle(prefetcher);
  EXPECT_EQ(store.stats().loads, 1u);  // seen once: no course yet, only the tile it is in
  // 4 m/s along +x: 30 s ahead is 120 m further, into tile 2 (and tile 3 begins at 150 m: not reached).
  prefetcher.observe("boat-1", 101.0, {14.0, y});
  waitUntilIdle(prefetcher);
  const auto stats = store.stats();
  EXPECT_EQ(stats.loads, 3u);  // tiles 0, 1, 2
  EXPECT_EQ(stats.tiles_loaded, 3u);
  for (int ix = 0; ix <= 2; ++ix) {
    store.tile({ix, 0});
  }
  EXPECT_EQ(store.stats().loads, 3u);  // the request path finds them in memory
  EXPECT_EQ(store.stats().hits - stats.hits, 3u);
}

TEST_F(service_tile_prefetcher, AFastBoatLooksAheadAtMostMaxAheadAndASilentOneNotAtAll) {
  map_store::TileStore store(path("map"), {});
  TilePrefetchConfig config = shortReach();
  config.max_ahead_m = 60.0;
  TilePrefetcher prefetcher(store, config);
  const double y = 0.5 * kTile;
  prefetcher.observe("fast", 0.0, {5.0, y});
  prefetcher.observe("fast", 1.0, {25.0, y});  // 20 m/s: 600 m in 30 s, capped at 60 m -> x = 85 m (+10 m reach), tile 1
  waitUntilIdle(prefetcher);
  EXPECT_EQ(store.stats().loads, 2u);
  prefetcher.observe("silent", 0.0, {260.0, y});
  prefetcher.observe("silent", 100.0, {280.0, y});  // 100 s apart: no velocity from that, only tile 5
  waitUntilIdle(prefetcher);
  EXPECT_EQ(store.stats().loads, 3u);
  EXPECT_NE(store.tile({5, 0}), nullptr);
  EXPECT_EQ(store.stats().loads, 3u);
}

TEST_F(service_tile_prefetcher, LookaheadZeroLoadsNothing) {
  map_store::TileStore store(path("map"), {});
  TilePrefetchConfig config = shortReach();
  config.lookahead_s = 0.0;
  {
    TilePrefetcher prefetcher(store, config);
    prefetcher.observe("boat-1", 0.0, {10.0, 10.0});
    prefetcher.observe("boat-1", 1.0, {14.0, 10.0});
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(prefetcher.stats().tracks, 0u);
  }
  EXPECT_EQ(store.stats().loads, 0u);
}

}  // namespace
}  // namespace rivermap::service
