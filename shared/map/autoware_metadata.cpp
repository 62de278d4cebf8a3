#include "shared/map/autoware_metadata.hpp"

#include <cmath>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"

namespace rivermap::map {

std::string autowareMetadataText(const std::vector<TileId>& tiles, double tile_size_m) {
  if (!(tile_size_m >= 1.0) || tile_size_m != std::floor(tile_size_m) || tile_size_m > 1e6)
    throw InputError("Autoware metadata: tile size " + std::to_string(tile_size_m) +
                     " m is not a whole number of metres (Autoware reads tile corners as integers)");
  const long long size = static_cast<long long>(tile_size_m);
  std::string text = "# Autoware divided point cloud map metadata (rivermap map folder; the PCD files are in tiles/)\n";
  text += "x_resolution: " + std::to_string(size) + ".0\n";
  text += "y_resolution: " + std::to_string(size) + ".0\n";
  for (const TileId tile : tiles)
    text += tileStem(tile) + ".pcd: [" + std::to_string(static_cast<long long>(tile.ix) * size) + ", " +
            std::to_string(static_cast<long long>(tile.iy) * size) + "]\n";
  return text;
}

void writeAutowareMetadata(const std::filesystem::path& path, const std::vector<TileId>& tiles, double tile_size_m) {
  io::writeFileAtomically(path, autowareMetadataText(tiles, tile_size_m));
}

}  // namespace rivermap::map
