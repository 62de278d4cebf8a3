// Tile chunks as a boat receives them from the shore (or from anyone on the domain): chunk headers and data from
// the input, reassembled by the boat's tile cache, which must refuse what does not add up without crashing or
// allocating what a header claims.
#include <cstring>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "client/link/tile_cache.hpp"
#include "shared/core/input_error.hpp"

namespace {

struct Reader {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  template <typename T>
  T take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size - at);
    std::memcpy(&value, data + at, n);
    at += n;
    return value;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("rivermap_fuzz_tiles_" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  try {
    rivermap::link::TileCache cache(folder);
    Reader in{data, size};
    for (int i = 0; i < 64 && in.at < in.size; ++i) {
      rivermap_msg_TileChunk chunk{};
      chunk.tile.ix = in.take<std::int8_t>();
      chunk.tile.iy = in.take<std::int8_t>();
      chunk.tile.version = in.take<std::uint8_t>();
      chunk.file = in.take<std::uint8_t>() % 2 ? rivermap_msg_TILE_OCTOMAP : rivermap_msg_TILE_PCD;
      chunk.chunk_index = in.take<std::uint32_t>();
      chunk.chunk_count = in.take<std::uint32_t>();
      chunk.total_bytes = in.take<std::uint32_t>();
      const std::uint16_t length = std::min<std::uint16_t>(in.take<std::uint16_t>(), static_cast<std::uint16_t>(in.size - in.at));
      std::memset(chunk.sha256, 'a', sizeof chunk.sha256 - 1);
      std::vector<std::uint8_t> bytes(data + in.at, data + in.at + length);
      in.at += length;
      chunk.data._buffer = bytes.data();
      chunk.data._length = chunk.data._maximum = length;
      cache.accept(chunk);
    }
    (void)cache.takeErrors();
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
