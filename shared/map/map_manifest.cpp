#include "shared/map/map_manifest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "shared/core/input_error.hpp"
#include "shared/geo/projection_json.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/json_file.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::map {

namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// ------------------------------------------------------------------------------------------------ reading

/// The fields of one JSON object, named by their path from the root ("tiles[3].version") in every error.
class Fields {
 public:
  Fields(const json& object, std::string file, std::string prefix)
      : object_(object), file_(std::move(file)), prefix_(std::move(prefix)) {
    if (!object_.is_object()) fail("", "expected a JSON object, got " + object_.dump());
  }

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    const std::string name = prefix_.empty() ? key : key.empty() ? prefix_ : prefix_ + "." + key;
    throw InputError(file_ + ": field " + (name.empty() ? "(root)" : name) + ": " + why);
  }
  std::string name(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

  const json& at(const std::string& key) const {
    const auto it = object_.find(key);
    if (it == object_.end()) fail(key, "missing");
    return *it;
  }
  Fields object(const std::string& key) const { return Fields(at(key), file_, name(key)); }
  bool has(const std::string& key) const { return object_.contains(key); }

  double number(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_number()) fail(key, "expected a number, got " + v.dump());
    const double value = v.get<double>();
    if (!std::isfinite(value)) fail(key, "not finite");
    return value;
  }
  double positive(const std::string& key) const {
    const double value = number(key);
    if (!(value > 0.0)) fail(key, "must be > 0, got " + at(key).dump());
    return value;
  }
  double fraction(const std::string& key) const {
    const double value = number(key);
    if (value < 0.0 || value > 1.0) fail(key, "must be within [0, 1], got " + at(key).dump());
    return value;
  }
  long long integer(const std::string& key, long long min, long long max) const {
    const json& v = at(key);
    if (!v.is_number_integer()) fail(key, "expected an integer, got " + v.dump());
    const long long value = v.get<long long>();
    if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(max))
      fail(key, "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]: " + v.dump());
    if (value < min || value > max)
      fail(key, "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]: " + v.dump());
    return value;
  }
  std::string text(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_string()) fail(key, "expected a string, got " + v.dump());
    return v.get<std::string>();
  }
  bool boolean(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_boolean()) fail(key, "expected true or false, got " + v.dump());
    return v.get<bool>();
  }
  Eigen::Vector3d vector3(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_array() || v.size() != 3) fail(key, "expected [x, y, z], got " + v.dump());
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      if (!v[static_cast<std::size_t>(i)].is_number()) fail(key, "expected [x, y, z], got " + v.dump());
      out[i] = v[static_cast<std::size_t>(i)].get<double>();
      if (!std::isfinite(out[i])) fail(key, "not finite");
    }
    return out;
  }
  const json& array(const std::string& key) const {
    const json& v = at(key);
    if (!v.is_array()) fail(key, "expected an array, got " + v.dump().substr(0, 80));
    return v;
  }
  const std::string& file() const { return file_; }

 private:
  const json& object_;
  std::string file_;
  std::string prefix_;
};

std::string indexed(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }

HeightBand bandFrom(const Fields& f) {
  HeightBand band;
  band.above_water_min_m = f.number("above_water_min_m");
  band.above_water_max_m = f.number("above_water_max_m");
  if (band.above_water_min_m >= band.above_water_max_m) f.fail("above_water_max_m", "must be above above_water_min_m");
  band.map_z_min_m = f.number("map_z_min_m");
  band.map_z_max_m = f.number("map_z_max_m");
  if (band.map_z_min_m >= band.map_z_max_m) f.fail("map_z_max_m", "must be above map_z_min_m");
  return band;
}

BuildSettings buildFrom(const Fields& f) {
  BuildSettings b;
  b.lidar = f.text("lidar");
  b.min_range_m = f.number("min_range_m");
  b.max_range_m = f.positive("max_range_m");
  b.min_points_per_voxel = static_cast<int>(f.integer("min_points_per_voxel", 1, 1000000));
  b.smoothing_radius_m = f.number("smoothing_radius_m");
  b.transient_removal = f.boolean("transient_removal");
  b.octree_resolution_m = f.positive("octree_resolution_m");
  b.octree_sweep_step = static_cast<int>(f.integer("octree_sweep_step", 1, 1000000));
  b.octree_max_range_m = f.positive("octree_max_range_m");
  b.octree_band_margin_m = f.number("octree_band_margin_m");
  b.octree_free_margin_m = f.number("octree_free_margin_m");
  b.octree_free_margin_per_m = f.number("octree_free_margin_per_m");
  b.free_probability = f.fraction("free_probability");
  return b;
}

PassProvenance passFrom(const Fields& f) {
  PassProvenance p;
  p.folder = f.text("folder");
  p.scenario = f.text("scenario");
  p.pass = f.text("pass");
  p.start_utc = f.text("start_utc");
  p.water_level_m = f.number("water_level_m");
  // Maps built before 2026-12-21 took the gauge's value and say nothing about it.
  p.gauge_water_level_m = f.has("gauge_water_level_m") ? f.number("gauge_water_level_m") : p.water_level_m;
  p.water_level_source = f.has("water_level_source") ? f.text("water_level_source") : "gauge";
  if (f.has("measured_water_level_m") && !f.at("measured_water_level_m").is_null())
    p.measured_water_level_m = f.number("measured_water_level_m");
  if (p.water_level_source != "measured" && p.water_level_source != "gauge")
    f.fail("water_level_source", "'" + p.water_level_source + "' is neither \"measured\" nor \"gauge\"");
  p.trajectory = f.text("trajectory");
  p.sweeps_total = static_cast<std::size_t>(f.integer("sweeps_total", 0, std::numeric_limits<std::int64_t>::max()));
  p.sweeps_used = static_cast<std::size_t>(f.integer("sweeps_used", 0, static_cast<long long>(p.sweeps_total)));
  const Fields g = f.object("gnss");
  p.gnss.epochs = static_cast<std::size_t>(g.integer("epochs", 0, std::numeric_limits<std::int64_t>::max()));
  p.gnss.fixed = g.fraction("fixed");
  p.gnss.float_ = g.fraction("float");
  p.gnss.other = g.fraction("other");
  p.gnss.none = g.fraction("none");
  const double sum = p.gnss.fixed + p.gnss.float_ + p.gnss.other + p.gnss.none;
  if (p.gnss.epochs > 0 && std::abs(sum - 1.0) > 1e-6) g.fail("none", "the four fractions sum to " + std::to_string(sum) + ", not 1");
  return p;
}

TileEntry tileFrom(const Fields& f) {
  TileEntry t;
  t.id.ix = static_cast<std::int32_t>(f.integer("ix", std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()));
  t.id.iy = static_cast<std::int32_t>(f.integer("iy", std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max()));
  t.pcd = f.text("pcd");
  if (t.pcd != tilePcdPath(t.id)) f.fail("pcd", "'" + t.pcd + "' is not '" + tilePcdPath(t.id) + "' (the path of tile ix, iy)");
  t.bt = f.text("bt");
  if (t.bt != tileBtPath(t.id)) f.fail("bt", "'" + t.bt + "' is not '" + tileBtPath(t.id) + "' (the path of tile ix, iy)");
  t.points = static_cast<std::size_t>(f.integer("points", 1, std::numeric_limits<std::int32_t>::max()));
  t.version = f.integer("version", 1, std::numeric_limits<std::int64_t>::max());
  t.pcd_sha256 = f.text("pcd_sha256");
  if (!isSha256Hex(t.pcd_sha256)) f.fail("pcd_sha256", "'" + t.pcd_sha256 + "' is not 64 lowercase hex digits");
  t.bt_sha256 = f.text("bt_sha256");
  if (!isSha256Hex(t.bt_sha256)) f.fail("bt_sha256", "'" + t.bt_sha256 + "' is not 64 lowercase hex digits");
  if (f.has("search")) {
    t.search = f.text("search");
    if (t.search != tileSearchPath(t.id)) f.fail("search", "'" + t.search + "' is not '" + tileSearchPath(t.id) + "' (the path of tile ix, iy)");
    t.search_sha256 = f.text("search_sha256");
    if (!isSha256Hex(t.search_sha256)) f.fail("search_sha256", "'" + t.search_sha256 + "' is not 64 lowercase hex digits");
  }
  t.bounds_min_m = f.vector3("bounds_min_m");
  t.bounds_max_m = f.vector3("bounds_max_m");
  if ((t.bounds_min_m.array() > t.bounds_max_m.array()).any()) f.fail("bounds_max_m", "below bounds_min_m");
  return t;
}

MapUpdateRecord updateFrom(const Fields& f) {
  MapUpdateRecord u;
  u.map_version = f.integer("map_version", 1, std::numeric_limits<std::int64_t>::max());
  u.applied_utc = f.text("applied_utc");
  u.kind = f.text("kind");
  if (u.kind != "added" && u.kind != "removed") f.fail("kind", "'" + u.kind + "' is neither \"added\" nor \"removed\"");
  u.voxels = static_cast<std::size_t>(f.integer("voxels", 1, std::numeric_limits<std::int32_t>::max()));
  u.voxel_m = f.positive("voxel_m");
  u.points_added = static_cast<std::size_t>(f.integer("points_added", 0, std::numeric_limits<std::int32_t>::max()));
  u.points_removed = static_cast<std::size_t>(f.integer("points_removed", 0, std::numeric_limits<std::int32_t>::max()));
  const json& tiles = f.array("tiles");
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const json& t = tiles[i];
    const auto index = [&t](std::size_t k) {
      return t[k].is_number_integer() && t[k].get<long long>() >= std::numeric_limits<std::int32_t>::min() &&
             t[k].get<long long>() <= std::numeric_limits<std::int32_t>::max() && !(t[k].is_number_unsigned() && t[k].get<unsigned long long>() > 0x7fffffffull);
    };
    if (!t.is_array() || t.size() != 2 || !index(0) || !index(1))
      f.fail(indexed("tiles", i), "expected [ix, iy] (32-bit integers), got " + t.dump());
    u.tiles.push_back({t[0].get<std::int32_t>(), t[1].get<std::int32_t>()});
  }
  u.min_m = f.vector3("min_m");
  u.max_m = f.vector3("max_m");
  const auto texts = [&f](const std::string& key) {
    std::vector<std::string> out;
    const json& list = f.array(key);
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (!list[i].is_string()) f.fail(indexed(key, i), "expected a string, got " + list[i].dump());
      out.push_back(list[i].get<std::string>());
    }
    return out;
  };
  u.boats = texts("boats");
  u.days = texts("days");
  u.first_seen_utc = f.text("first_seen_utc");
  u.last_seen_utc = f.text("last_seen_utc");
  u.votes_changed = static_cast<std::size_t>(f.integer("votes_changed", 0, std::numeric_limits<std::int64_t>::max()));
  u.votes_same = static_cast<std::size_t>(f.integer("votes_same", 0, std::numeric_limits<std::int64_t>::max()));
  return u;
}

json updateJson(const MapUpdateRecord& u) {
  json tiles = json::array();
  for (const TileId id : u.tiles) tiles.push_back({id.ix, id.iy});
  return {{"map_version", u.map_version}, {"applied_utc", u.applied_utc}, {"kind", u.kind}, {"voxels", u.voxels},
          {"voxel_m", u.voxel_m}, {"points_added", u.points_added}, {"points_removed", u.points_removed},
          {"tiles", tiles}, {"min_m", vec3(u.min_m)}, {"max_m", vec3(u.max_m)}, {"boats", u.boats}, {"days", u.days},
          {"first_seen_utc", u.first_seen_utc}, {"last_seen_utc", u.last_seen_utc},
          {"votes_changed", u.votes_changed}, {"votes_same", u.votes_same}};
}

}  // namespace

const TileEntry* MapManifest::findTile(TileId id) const {
  for (const auto& tile : tiles)
    if (tile.id == id) return &tile;
  return nullptr;
}

std::size_t MapManifest::pointCount() const {
  std::size_t n = 0;
  for (const auto& tile : tiles) n += tile.points;
  return n;
}

std::string tilePcdPath(TileId id) { return "tiles/" + tileStem(id) + ".pcd"; }
std::string tileBtPath(TileId id) { return "tiles/" + tileStem(id) + ".bt"; }
std::string tileSearchPath(TileId id) { return "tiles/" + tileStem(id) + ".search"; }

void writeMapManifest(const std::filesystem::path& path, const MapManifest& m) {
  json tiles = json::array();
  std::vector<TileEntry> sorted = m.tiles;
  std::sort(sorted.begin(), sorted.end(), [](const TileEntry& a, const TileEntry& b) { return a.id < b.id; });
  for (const auto& t : sorted) {
    json tile = {{"ix", t.id.ix}, {"iy", t.id.iy}, {"pcd", t.pcd}, {"bt", t.bt}, {"points", t.points},
                 {"version", t.version}, {"pcd_sha256", t.pcd_sha256}, {"bt_sha256", t.bt_sha256},
                 {"bounds_min_m", vec3(t.bounds_min_m)}, {"bounds_max_m", vec3(t.bounds_max_m)}};
    if (!t.search.empty()) tile["search"] = t.search, tile["search_sha256"] = t.search_sha256;
    tiles.push_back(std::move(tile));
  }
  json passes = json::array();
  for (const auto& p : m.passes)
    passes.push_back({{"folder", p.folder}, {"scenario", p.scenario}, {"pass", p.pass}, {"start_utc", p.start_utc},
                      {"water_level_m", p.water_level_m}, {"gauge_water_level_m", p.gauge_water_level_m},
                      {"water_level_source", p.water_level_source},
                      {"measured_water_level_m", p.measured_water_level_m ? json(*p.measured_water_level_m) : json(nullptr)},
                      {"trajectory", p.trajectory},
                      {"sweeps_total", p.sweeps_total}, {"sweeps_used", p.sweeps_used},
                      {"gnss", {{"epochs", p.gnss.epochs}, {"fixed", p.gnss.fixed}, {"float", p.gnss.float_},
                                {"other", p.gnss.other}, {"none", p.gnss.none}}}});
  json updates = json::array();
  for (const auto& u : m.updates) updates.push_back(updateJson(u));
  const BuildSettings& b = m.build;
  json root = {
      {"format", "rivermap-map"},
      {"format_version", m.format_version},
      {"map_version", m.map_version},
      {"built_utc", m.built_utc},
      {"projection", geo::toJson(m.projection)},
      {"tile_size_m", m.tile_size_m},
      {"voxel_size_m", m.voxel_size_m},
      {"height_band", {{"above_water_min_m", m.band.above_water_min_m}, {"above_water_max_m", m.band.above_water_max_m},
                       {"map_z_min_m", m.band.map_z_min_m}, {"map_z_max_m", m.band.map_z_max_m}}},
      {"build", {{"lidar", b.lidar}, {"min_range_m", b.min_range_m}, {"max_range_m", b.max_range_m},
                 {"min_points_per_voxel", b.min_points_per_voxel}, {"smoothing_radius_m", b.smoothing_radius_m},
                 {"transient_removal", b.transient_removal},
                 {"octree_resolution_m", b.octree_resolution_m}, {"octree_sweep_step", b.octree_sweep_step},
                 {"octree_max_range_m", b.octree_max_range_m}, {"octree_band_margin_m", b.octree_band_margin_m},
                 {"octree_free_margin_m", b.octree_free_margin_m}, {"octree_free_margin_per_m", b.octree_free_margin_per_m},
                 {"free_probability", b.free_probability}}},
      {"passes", passes},
      {"tiles", tiles}};
  if (!m.updates.empty()) root["updates"] = std::move(updates);
  io::writeFileAtomically(path, root.dump(2) + "\n");
}

MapManifest readMapManifest(const std::filesystem::path& path) {
  const json root = io::readJsonFile(path);
  const Fields f(root, path.string(), "");
  if (f.text("format") != "rivermap-map") f.fail("format", "'" + f.text("format") + "' is not 'rivermap-map'");
  MapManifest m;
  m.format_version = static_cast<int>(f.integer("format_version", 0, 1000000));
  if (m.format_version != kMapFormatVersion)
    f.fail("format_version", std::to_string(m.format_version) + ", this build reads " + std::to_string(kMapFormatVersion));
  m.map_version = f.integer("map_version", 1, std::numeric_limits<std::int64_t>::max());
  m.built_utc = f.text("built_utc");
  m.projection = geo::projectionSpecFromJson(f.at("projection"), path.string() + ": projection");
  m.tile_size_m = f.positive("tile_size_m");
  if (m.tile_size_m != std::floor(m.tile_size_m))
    f.fail("tile_size_m", "must be a whole number of metres (Autoware reads tile corners as integers), got " +
                              f.at("tile_size_m").dump());
  m.voxel_size_m = f.positive("voxel_size_m");
  m.band = bandFrom(f.object("height_band"));
  m.build = buildFrom(f.object("build"));
  const json& passes = f.array("passes");
  for (std::size_t i = 0; i < passes.size(); ++i) m.passes.push_back(passFrom(Fields(passes[i], path.string(), indexed("passes", i))));
  const json& tiles = f.array("tiles");
  std::set<TileId> seen;
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const Fields t(tiles[i], path.string(), indexed("tiles", i));
    TileEntry entry = tileFrom(t);
    if (!seen.insert(entry.id).second) t.fail("ix", "tile " + tileStem(entry.id) + " is listed twice");
    // Bounds must lie in the tile's square: a point outside would be served from the wrong tile.
    const Eigen::Vector2d low = tileLowerLeft_m(entry.id, m.tile_size_m);
    if (entry.bounds_min_m.x() < low.x() || entry.bounds_min_m.y() < low.y() ||
        entry.bounds_max_m.x() >= low.x() + m.tile_size_m || entry.bounds_max_m.y() >= low.y() + m.tile_size_m)
      t.fail("bounds_min_m", "bounds leave the tile's square [" + std::to_string(low.x()) + ", " +
                                 std::to_string(low.x() + m.tile_size_m) + ") x [" + std::to_string(low.y()) + ", " +
                                 std::to_string(low.y() + m.tile_size_m) + ")");
    m.tiles.push_back(std::move(entry));
  }
  std::sort(m.tiles.begin(), m.tiles.end(), [](const TileEntry& a, const TileEntry& b) { return a.id < b.id; });
  if (f.has("updates")) {
    const json& updates = f.array("updates");
    for (std::size_t i = 0; i < updates.size(); ++i) {
      const Fields u(updates[i], path.string(), indexed("updates", i));
      m.updates.push_back(updateFrom(u));
      if (m.updates.back().map_version > m.map_version)
        u.fail("map_version", std::to_string(m.updates.back().map_version) + " is above the map's " + std::to_string(m.map_version));
    }
  }
  return m;
}

}  // namespace rivermap::map
