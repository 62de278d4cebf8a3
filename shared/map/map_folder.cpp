#include "shared/map/map_folder.hpp"

#include "shared/core/input_error.hpp"
#include "shared/io/lidar_pcd.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::map {

namespace {

void verifyFile(const std::filesystem::path& file, const std::string& expected) {
  if (!std::filesystem::exists(file)) throw InputError(file.string() + ": missing (listed in map.json)");
  const std::string actual = sha256FileHex(file);
  if (actual != expected)
    throw InputError(file.string() + ": checksum mismatch: map.json has sha256 " + expected + ", the file has " + actual +
                     " (corrupt or replaced tile)");
}

}  // namespace

MapManifest readMapFolder(const std::filesystem::path& map_folder) { return readMapManifest(map_folder / kManifestFile); }

void verifyTile(const std::filesystem::path& map_folder, const TileEntry& tile) {
  verifyFile(map_folder / tile.pcd, tile.pcd_sha256);
  verifyFile(map_folder / tile.bt, tile.bt_sha256);
}

std::vector<Eigen::Vector3f> readTilePoints(const std::filesystem::path& map_folder, const TileEntry& tile) {
  const std::filesystem::path file = map_folder / tile.pcd;
  thread_local io::LidarCloud cloud;
  io::readLidarPcd(file, cloud);
  if (cloud.size() != tile.points)
    throw InputError(file.string() + ": " + std::to_string(cloud.size()) + " points, map.json says " +
                     std::to_string(tile.points));
  std::vector<Eigen::Vector3f> points;
  points.reserve(cloud.size());
  for (const auto& p : cloud) points.emplace_back(p.x, p.y, p.z);
  return points;
}

}  // namespace rivermap::map
