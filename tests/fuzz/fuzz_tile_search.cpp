// A tile's stored search structures (tiles/*.search) as the server reads them. Random bytes would stop at the
// magic; so the input is a damage to a valid file: the harness serializes a small tile once (a wall and a
// post, coarse grid settings), and each input gives the length to cut it to (4 bytes, little-endian, taken
// modulo the file size + 1; 0xFFFFFFFF keeps it whole) and then (offset: 2 bytes, value: 1 byte) patches.
// What the reader accepts is then queried at every voxel and grid cell it claims to hold: an offset the
// checks let through would read out of bounds here, under ASan.
#include <cmath>
#include <string>
#include <vector>

#include "server/map_store/tile_search_file.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using rivermap::map_store::MapTile;
using rivermap::map_store::MapTileConfig;
using rivermap::map_store::MapTileGeometry;

struct Reference {
  MapTileGeometry geometry;
  MapTileConfig config;
  std::string bytes;
};

const Reference& reference() {
  static const Reference made = [] {
    Reference r;
    r.geometry.tile_size_m = 8.0;
    r.geometry.band_min_z_m = 0.0;
    r.geometry.band_max_z_m = 2.0;
    r.config.grid.resolution_m = 1.0;
    r.config.grid.levels = 3;
    std::vector<Eigen::Vector3f> points;
    for (float x = 0.5f; x < 7.5f; x += 0.1f)
      for (float z = 0.2f; z < 1.8f; z += 0.1f) points.emplace_back(x, 3.0f, z);  // a wall
    for (float z = 0.2f; z < 1.8f; z += 0.05f) points.emplace_back(6.0f, 6.0f, z);  // a post
    const MapTile tile({0, 0}, points, r.geometry, r.config);
    const std::filesystem::path file = std::filesystem::temp_directory_path() / ("rivermap_fuzz_tile_search_" + std::to_string(::getpid()));
    rivermap::map_store::writeTileSearchFile(file, tile, r.config);
    r.bytes = rivermap::io::readFile(file);
    std::filesystem::remove(file);
    return r;
  }();
  return made;
}

// Every lookup a relocalizer could make of the tile, around the tile and a little beyond.
void query(const MapTile& tile) {
  rivermap::registration::MapNeighbor neighbor;
  for (std::int64_t x = -2; x < 11; ++x)
    for (std::int64_t y = -2; y < 11; ++y)
      for (std::int64_t z = -2; z < 4; ++z) {
        const std::int64_t voxel[3] = {x, y, z};
        float best_d2 = 1e9f;
        tile.points().nearestInVoxel(Eigen::Vector3f(static_cast<float>(x) + 0.3f, static_cast<float>(y) + 0.6f, static_cast<float>(z) + 0.5f), voxel,
                                       best_d2, neighbor);
      }
  volatile unsigned sum = 0;
  for (int level = 0; level < tile.grid().levels(); ++level)
    for (std::int64_t cx = -40; cx < 60; ++cx)
      for (std::int64_t cy = -40; cy < 60; cy += 3) sum = sum + tile.grid().at(level, cx, cy);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Reference& r = reference();
  std::string bytes = r.bytes;
  rivermap::fuzz::cutAndPatch(bytes, data, size);
  rivermap::fuzz::MemoryFile file(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  try {
    if (const auto tile = rivermap::map_store::readTileSearchFile(file.path(), {0, 0}, r.geometry, r.config)) query(*tile);
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
