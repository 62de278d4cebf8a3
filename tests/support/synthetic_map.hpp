#pragma once
// A map folder written by a test: a grid of 50 m tiles, each holding two vertical walls in the height band,
// as real binary PCD files with their SHA-256 in map.json (the .bt files are placeholders: nothing here
// parses them). Used by the tile store and the service tests.
#include <filesystem>
#include <functional>

#include "shared/io/atomic_file.hpp"
#include "shared/io/lidar_pcd.hpp"
#include "shared/map/map_manifest.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::test {

constexpr double kSyntheticTileSize = 50.0;

/// `wall_offset_m(id)` moves the tile's first wall (a changed tile); `version(id)` is written to map.json.
inline map::MapManifest writeSyntheticMap(const std::filesystem::path& folder, int columns = 3, int rows = 2,
                                          const std::function<double(map::TileId)>& wall_offset_m = {},
                                          const std::function<long long(map::TileId)>& version = {}) {
  std::filesystem::create_directories(folder / "tiles");
  map::MapManifest manifest;
  manifest.tile_size_m = kSyntheticTileSize;
  manifest.voxel_size_m = 0.1;
  manifest.band.map_z_min_m = 1.5;
  manifest.band.map_z_max_m = 2.5;
  manifest.built_utc = "2026-12-13T00:00:00Z";
  manifest.build.lidar = "vlp32c";
  manifest.build.min_range_m = 1.0;
  manifest.build.max_range_m = 100.0;
  manifest.build.octree_resolution_m = 0.2;
  manifest.build.octree_max_range_m = 60.0;
  manifest.build.octree_band_margin_m = 1.0;
  manifest.build.free_probability = 0.2;
  for (int iy = 0; iy < rows; ++iy) {
    for (int ix = 0; ix < columns; ++ix) {
      const map::TileId id{ix, iy};
      const double offset = wall_offset_m ? wall_offset_m(id) : 0.0;
      std::vector<Eigen::Vector3f> points;
      const Eigen::Vector2d lower = map::tileLowerLeft_m(id, kSyntheticTileSize);
      for (double s = 0.5; s < kSyntheticTileSize - 0.5; s += 0.1) {
        for (double z = 1.55; z < 2.5; z += 0.1) {
          points.emplace_back(lower.x() + s, lower.y() + 10.0 + offset, z);
          points.emplace_back(lower.x() + 20.0, lower.y() + s, z);
        }
      }
      map::TileEntry entry;
      entry.id = id;
      entry.pcd = map::tilePcdPath(id);
      entry.bt = map::tileBtPath(id);
      entry.points = points.size();
      entry.version = version ? version(id) : 1;
      io::writeXyzPcd(folder / entry.pcd, points);
      io::writeFileAtomically(folder / entry.bt, "octree of " + map::tileStem(id));
      entry.pcd_sha256 = map::sha256FileHex(folder / entry.pcd);
      entry.bt_sha256 = map::sha256FileHex(folder / entry.bt);
      Eigen::Vector3f low = points.front(), high = points.front();
      for (const auto& p : points) {
        low = low.cwiseMin(p);
        high = high.cwiseMax(p);
      }
      entry.bounds_min_m = low.cast<double>();
      entry.bounds_max_m = high.cast<double>();
      manifest.tiles.push_back(entry);
    }
  }
  map::writeMapManifest(folder / "map.json", manifest);
  return manifest;
}

}  // namespace rivermap::test
