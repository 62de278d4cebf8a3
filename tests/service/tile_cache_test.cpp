// The boat's tile cache refuses chunk headers that cannot be right before it allocates anything: a file bigger
// than a tile can be, a chunk count that does not fit the size, too many files in flight.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "client/link/tile_cache.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::link {
namespace {

class service_tile_cache : public test::TempDirTest {};

rivermap_msg_TileChunk chunk(int ix, std::uint32_t index, std::uint32_t count, std::uint32_t total, std::vector<std::uint8_t>& data) {
  rivermap_msg_TileChunk c{};
  c.tile = {ix, 0, 1};
  c.file = rivermap_msg_TILE_PCD;
  c.chunk_index = index;
  c.chunk_count = count;
  c.total_bytes = total;
  c.data._buffer = data.data();
  c.data._length = c.data._maximum = static_cast<std::uint32_t>(data.size());
  return c;
}

TEST_F(service_tile_cache, RefusesWhatCannotBeATileFile) {
  TileCache cache(path("tiles"));
  std::vector<std::uint8_t> data(16, 7);
  cache.accept(chunk(0, 0, 1, 0xffffffffu, data));                // 4 GiB claimed
  cache.accept(chunk(1, 0, 3, 16, data));                          // 16 bytes are one chunk, not three
  cache.accept(chunk(2, 0, 1, 2 * rivermap_msg_kMaxChunkBytes, data));  // two chunks' worth in one
  const auto errors = cache.takeErrors();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("more than"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("chunk_count 3 does not fit total_bytes 16"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("chunk_count 1 does not fit"), std::string::npos) << errors[2];
  EXPECT_EQ(cache.stats().rejected_files, 3u);
}

TEST_F(service_tile_cache, BoundsTheFilesInFlight) {
  TileCache cache(path("tiles"));
  std::vector<std::uint8_t> data(16, 7);
  for (int i = 0; i < static_cast<int>(TileCache::kMaxInFlight); ++i) cache.accept(chunk(i, 0, 2, rivermap_msg_kMaxChunkBytes + 16, data));
  EXPECT_TRUE(cache.takeErrors().empty());
  cache.accept(chunk(999, 0, 2, rivermap_msg_kMaxChunkBytes + 16, data));
  const auto errors = cache.takeErrors();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("files in flight"), std::string::npos) << errors[0];
  cache.accept(chunk(3, 1, 2, rivermap_msg_kMaxChunkBytes + 16, data));  // a file already in flight goes on
  EXPECT_EQ(cache.takeErrors().size(), 1u);  // ... and completes, to a checksum mismatch (the data is made up)
}

}  // namespace
}  // namespace rivermap::link
