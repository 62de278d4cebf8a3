#include "server/map_update/change_list_json.hpp"

#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>
#include <set>

namespace rivermap::map_update {
namespace {

using nlohmann::json;

json vectorJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

/// The tiles the change's box meets.
json tilesOf(const MapChange& change, double tile_size_m) {
  const map::TileId low = map::tileOf(change.min_m.x(), change.min_m.y(), tile_size_m);
  const map::TileId high = map::tileOf(std::nextafter(change.max_m.x(), -INFINITY), std::nextafter(change.max_m.y(), -INFINITY), tile_size_m);
  json tiles = json::array();
  for (std::int32_t iy = low.iy; iy <= high.iy; ++iy)
    for (std::int32_t ix = low.ix; ix <= high.ix; ++ix) tiles.push_back(json::array({ix, iy}));
  return tiles;
}

}  // namespace

std::string utcDate(std::int64_t day) {
  const std::time_t t = static_cast<std::time_t>(day * 86400);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[16];
  std::strftime(text, sizeof text, "%Y-%m-%d", &tm);
  return text;
}

std::string utcTime(double stamp_s) {
  const double whole_s = std::floor(stamp_s);
  const std::time_t t = static_cast<std::time_t>(whole_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[40];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", std::min(999, static_cast<int>(std::lround(1e3 * (stamp_s - whole_s)))));
  return text;
}

std::string changeListJson(const std::vector<MapChange>& changes, const ChangeMonitorStats& stats, long long map_version,
                           double tile_size_m) {
  json list = json::array();
  for (const auto& c : changes) {
    json days = json::array();
    for (const auto day : c.provenance.days) days.push_back(utcDate(day));
    list.push_back({{"state", c.persistent ? "persistent" : "pending"},
                    {"kind", toString(c.kind)},
                    {"tiles", tilesOf(c, tile_size_m)},
                    {"min_m", vectorJson(c.min_m)},
                    {"max_m", vectorJson(c.max_m)},
                    {"voxels", c.voxels.size()},
                    {"boats", c.provenance.boats},
                    {"days", days},
                    {"first_seen_utc", utcTime(c.provenance.first_seen_s)},
                    {"last_seen_utc", utcTime(c.provenance.last_seen_s)},
                    {"voxel_votes_changed", c.provenance.voxel_votes_changed},
                    {"voxel_votes_same", c.provenance.voxel_votes_same}});
  }
  const json scans = {{"offered", stats.offered}, {"used", stats.used}, {"ignored", stats.ignored},
                      {"dropped", stats.dropped}, {"observe_ms", stats.observe_ms}, {"last_ignored_reason", stats.last_ignored_reason}};
  const json document = {{"map_version", map_version}, {"tiles_read", stats.tiles_read}, {"tracked_voxels", stats.tracked_voxels},
                         {"scans", scans}, {"changes", list}};
  return document.dump(2) + "\n";
}

}  // namespace rivermap::map_update
