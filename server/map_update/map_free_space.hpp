#pragma once
// What the map's own survey saw free: the tiles' OctoMap trees (tiles/<stem>.bt, in the tile frame), read
// once per tile. A return off the map's surfaces is a new surface only where the survey saw free space; where
// it saw nothing (beyond the trees' 40 m rays, behind what it did see) the return is only unmapped, and a new
// viewpoint (the other direction, another tide) sees many such. OctoMap stays inside the .cpp.
#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <memory>

#include "shared/map/tile_id.hpp"

namespace rivermap::map_update {

class MapFreeSpace {
 public:
  explicit MapFreeSpace(double tile_size_m);
  ~MapFreeSpace();
  MapFreeSpace(const MapFreeSpace&) = delete;
  MapFreeSpace& operator=(const MapFreeSpace&) = delete;

  /// Reads the tile's tree; throws InputError naming the file when it is not an OctoMap binary tree.
  void addTile(map::TileId tile, const std::filesystem::path& bt_file);
  /// Whether the survey saw p free: its leaf is known and below the occupancy threshold. False in a tile
  /// without a tree, and where the tree knows nothing.
  bool seenFree(const Eigen::Vector3d& p_map) const;
  std::size_t tiles() const;

 private:
  struct Trees;
  double tile_size_m_;
  std::unique_ptr<Trees> trees_;
};

}  // namespace rivermap::map_update
