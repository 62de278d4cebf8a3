#include "server/map_store/tile_files.hpp"

#include <stdexcept>

#include "server/map_store/tile_search_file.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/lidar_pcd.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::map_store {

void writeTileFiles(const std::filesystem::path& folder, map::TileEntry& entry, const std::vector<Eigen::Vector3f>& points_map,
                    const std::string& bt, const MapTileGeometry& geometry, const MapTileConfig& config) {
  if (points_map.empty())
    throw std::invalid_argument("writeTileFiles: tile " + std::to_string(entry.id.ix) + "_" + std::to_string(entry.id.iy) + " has no points");
  entry.pcd = map::tilePcdPath(entry.id);
  entry.bt = map::tileBtPath(entry.id);
  entry.points = points_map.size();
  io::writeXyzPcd(folder / entry.pcd, points_map);
  io::writeFileAtomically(folder / entry.bt, bt);
  entry.pcd_sha256 = map::sha256FileHex(folder / entry.pcd);
  entry.bt_sha256 = map::sha256Hex(bt);
  storeTileSearch(folder, entry, points_map, geometry, config);
  entry.bounds_min_m = entry.bounds_max_m = points_map.front().cast<double>();
  for (const auto& p : points_map) {
    entry.bounds_min_m = entry.bounds_min_m.cwiseMin(p.cast<double>());
    entry.bounds_max_m = entry.bounds_max_m.cwiseMax(p.cast<double>());
  }
}

}  // namespace rivermap::map_store
