#include "server/map_store/map_tile.hpp"

#include <chrono>
#include <utility>

namespace rivermap::map_store {

MapTile::MapTile(map::TileId id, const std::vector<Eigen::Vector3f>& points_map, const MapTileGeometry& geometry,
                 const MapTileConfig& config)
    : id_(id), geometry_(geometry), input_points_(points_map.size()) {
  const auto start = std::chrono::steady_clock::now();
  points_ = TilePointIndex(points_map, config.points);
  grid_ = TileLikelihoodGrid(points_map, id.ix, id.iy, geometry.tile_size_m, geometry.band_min_z_m, geometry.band_max_z_m,
                             config.grid);
  build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

MapTile::MapTile(map::TileId id, const MapTileGeometry& geometry, std::size_t input_points, TilePointIndex points, TileLikelihoodGrid grid,
                 double load_s)
    : id_(id), geometry_(geometry), input_points_(input_points), points_(std::move(points)), grid_(std::move(grid)), build_s_(load_s) {}

MapTileGeometry tileGeometryOf(const map::MapManifest& manifest) {
  MapTileGeometry geometry;
  geometry.tile_size_m = manifest.tile_size_m;
  geometry.band_min_z_m = manifest.band.map_z_min_m;
  geometry.band_max_z_m = manifest.band.map_z_max_m;
  return geometry;
}

Eigen::Vector2d MapTile::lowerLeft_m() const { return map::tileLowerLeft_m(id_, geometry_.tile_size_m); }

}  // namespace rivermap::map_store
