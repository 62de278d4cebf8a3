#pragma once
// One base-map tile as the relocalizer searches it: the fine point index (points with plane normals in a
// global voxel hash, for LMedS point-to-plane ICP) and the coarse likelihood pyramid of its height band
// (for branch-and-bound over x, y, yaw). Built once when the tile is loaded and immutable afterwards, so a
// std::shared_ptr<const MapTile> can be read by any number of threads.
#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "server/map_store/tile_likelihood_grid.hpp"
#include "server/map_store/tile_point_index.hpp"
#include "shared/map/map_manifest.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::map_store {

/// Every tile of a map must be built with the same configuration (the tile set checks the grids agree).
struct MapTileConfig {
  PointIndexConfig points;
  LikelihoodGridConfig grid;
};

/// What the map folder says about the tile set as a whole.
struct MapTileGeometry {
  double tile_size_m = 50.0;   ///< map.json tile_size_m
  double band_min_z_m = 0.0;   ///< map.json band.map_z_min_m: the absolute height band of the coarse grid
  double band_max_z_m = 0.0;   ///< map.json band.map_z_max_m
};

/// The geometry map.json gives (tile size, the band's absolute heights).
MapTileGeometry tileGeometryOf(const map::MapManifest& manifest);

class MapTile {
 public:
  /// Builds the search structures from the tile's points (map frame, as map::readTilePoints returns them).
  /// Points outside the tile's square are kept (the index is global) but should not occur.
  MapTile(map::TileId id, const std::vector<Eigen::Vector3f>& points_map, const MapTileGeometry& geometry,
          const MapTileConfig& config);
  /// A tile from stored search structures (tile_search_file); `load_s` is what reading them took.
  MapTile(map::TileId id, const MapTileGeometry& geometry, std::size_t input_points, TilePointIndex points, TileLikelihoodGrid grid,
          double load_s);

  map::TileId id() const { return id_; }
  const MapTileGeometry& geometry() const { return geometry_; }
  Eigen::Vector2d lowerLeft_m() const;
  std::size_t inputPoints() const { return input_points_; }  ///< points given to the constructor
  const TilePointIndex& points() const { return points_; }
  const TileLikelihoodGrid& grid() const { return grid_; }
  double buildSeconds() const { return build_s_; }           ///< time the constructor took (or the stored structures' read)
  std::size_t memoryBytes() const { return sizeof(*this) + points_.memoryBytes() + grid_.memoryBytes(); }

 private:
  map::TileId id_;
  MapTileGeometry geometry_;
  std::size_t input_points_ = 0;
  TilePointIndex points_;
  TileLikelihoodGrid grid_;
  double build_s_ = 0.0;
};

}  // namespace rivermap::map_store
