#pragma once
// Map accuracy (issue 5, deliverable 2): the distance of every map point to the nearest true surface of the
// simulated world (the boxes present in the passes the map was built from), summarised overall, per tile and
// per river section. The water plane is not a surface here: the height band keeps it out of the map.
#include <filesystem>
#include <string>
#include <vector>

#include "server/mapping/box_index.hpp"
#include "server/mapping/section_lookup.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::mapping {

struct DistanceStats {
  std::size_t count = 0;
  double mean_m = 0.0, median_m = 0.0, p90_m = 0.0, max_m = 0.0;
  std::size_t beyond = 0;  ///< points with no surface within the search cap (counted at the cap)
};
/// Of `distances` (reordered).
DistanceStats distanceStats(std::vector<double>& distances, double cap_m);

struct MapAccuracy {
  struct Row {
    std::string name;  ///< "all", a section kind, "monotonous_wall", "unlabelled", or a tile stem
    DistanceStats stats;
  };
  Row overall;
  std::vector<Row> sections;  ///< all, open_sky, short_cover, long_cover, monotonous_wall (overlaps), unlabelled
  std::vector<Row> tiles;     ///< by tile id
  std::size_t boxes = 0;      ///< true surfaces scored against
  std::vector<std::string> notes;  ///< what could not be used (e.g. a pass folder without labels)
};

struct TilePoints {
  map::TileId id;
  std::vector<Eigen::Vector3f> points;
};

/// Map points further than this from every surface count at the cap (and as `beyond`).
inline constexpr double kAccuracyCap_m = 5.0;
/// Points without a trajectory pose this near count as "unlabelled".
inline constexpr double kSectionReach_m = 100.0;

MapAccuracy scoreMap(const std::vector<TilePoints>& tiles, const BoxIndex& boxes, const SectionLookup& sections);

/// Everything from the map folder: map.json, its tiles (checksums verified), the world (`world_json`, or when
/// empty the `world` of the first pass's manifest), the boxes present in the map's passes, and the section
/// labels of those passes (nearest pose of their LiDAR ground truth, else of the trajectory the map used).
/// Throws InputError naming the file for a bad map, world or pass name.
MapAccuracy evaluateMapFolder(const std::filesystem::path& map_folder, const std::filesystem::path& world_json = {});

/// A fixed-width table: sections, then up to max_tiles tiles (0: all).
std::string accuracyTable(const MapAccuracy& accuracy, std::size_t max_tiles = 0);
/// The same as JSON (units in the key names); atomic.
void writeAccuracyJson(const std::filesystem::path& path, const MapAccuracy& accuracy);

}  // namespace rivermap::mapping
