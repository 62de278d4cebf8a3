#include "server/map_update/map_free_space.hpp"

#include <octomap/OcTree.h>

#include "shared/core/input_error.hpp"

namespace rivermap::map_update {

struct MapFreeSpace::Trees {
  std::map<map::TileId, std::unique_ptr<octomap::OcTree>> by_tile;
};

MapFreeSpace::MapFreeSpace(double tile_size_m) : tile_size_m_(tile_size_m), trees_(std::make_unique<Trees>()) {}
MapFreeSpace::~MapFreeSpace() = default;

void MapFreeSpace::addTile(map::TileId tile, const std::filesystem::path& bt_file) {
  auto tree = std::make_unique<octomap::OcTree>(0.1);  // the file's resolution replaces it
  if (!tree->readBinary(bt_file.string())) throw InputError(bt_file.string() + ": not an OctoMap binary tree (.bt)");
  trees_->by_tile[tile] = std::move(tree);
}

bool MapFreeSpace::seenFree(const Eigen::Vector3d& p_map) const {
  const map::TileId tile = map::tileOf(p_map.x(), p_map.y(), tile_size_m_);
  const auto found = trees_->by_tile.find(tile);
  if (found == trees_->by_tile.end()) return false;
  const Eigen::Vector2d lower = map::tileLowerLeft_m(tile, tile_size_m_);
  const octomap::OcTreeNode* node = found->second->search(p_map.x() - lower.x(), p_map.y() - lower.y(), p_map.z());
  return node && !found->second->isNodeOccupied(node);
}

std::size_t MapFreeSpace::tiles() const { return trees_->by_tile.size(); }

}  // namespace rivermap::map_update
