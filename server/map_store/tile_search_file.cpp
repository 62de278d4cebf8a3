#include "server/map_store/tile_search_file.hpp"

#include <chrono>
#include <cstring>

#include "server/map_store/binary_codec.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"

namespace rivermap::map_store {

namespace {

constexpr char kMagic[8] = {'R', 'I', 'V', 'M', 'S', 'R', 'C', 'H'};
constexpr std::uint32_t kByteOrderMark = 0x01020304u;

// Everything the structures depend on besides the points, in a fixed order.
struct Settings {
  std::int32_t ix = 0, iy = 0;
  double tile_size_m = 0, band_min_z_m = 0, band_max_z_m = 0;
  double voxel_size_m = 0, point_spacing_m = 0, normal_radius_m = 0, max_thickness_m = 0, min_spread_m = 0;
  std::int32_t min_normal_neighbors = 0, octants = 0;
  double grid_resolution_m = 0, grid_sigma_m = 0;
  std::int32_t grid_levels = 0;

  Settings(map::TileId id, const MapTileGeometry& g, const MapTileConfig& c)
      : ix(id.ix), iy(id.iy), tile_size_m(g.tile_size_m), band_min_z_m(g.band_min_z_m), band_max_z_m(g.band_max_z_m),
        voxel_size_m(c.points.voxel_size_m), point_spacing_m(c.points.point_spacing_m), normal_radius_m(c.points.normal_radius_m),
        max_thickness_m(c.points.max_thickness_m), min_spread_m(c.points.min_spread_m), min_normal_neighbors(c.points.min_normal_neighbors),
        octants(c.points.octants ? 1 : 0), grid_resolution_m(c.grid.resolution_m), grid_sigma_m(c.grid.sigma_m), grid_levels(c.grid.levels) {}

  void write(BinaryWriter& out) const {
    out.put(ix), out.put(iy), out.put(tile_size_m), out.put(band_min_z_m), out.put(band_max_z_m);
    out.put(voxel_size_m), out.put(point_spacing_m), out.put(normal_radius_m), out.put(max_thickness_m), out.put(min_spread_m);
    out.put(min_normal_neighbors), out.put(octants), out.put(grid_resolution_m), out.put(grid_sigma_m), out.put(grid_levels);
  }
  /// Whether the stored settings are these (exactly: they were written from the same doubles).
  bool sameAs(BinaryReader& in) const {
    bool same = in.get<std::int32_t>("tile.ix") == ix;
    same = in.get<std::int32_t>("tile.iy") == iy && same;
    for (const double value : {tile_size_m, band_min_z_m, band_max_z_m, voxel_size_m, point_spacing_m, normal_radius_m, max_thickness_m,
                               min_spread_m})
      same = in.get<double>("settings") == value && same;
    same = in.get<std::int32_t>("settings.min_normal_neighbors") == min_normal_neighbors && same;
    same = in.get<std::int32_t>("settings.octants") == octants && same;
    same = in.get<double>("settings.grid_resolution_m") == grid_resolution_m && same;
    same = in.get<double>("settings.grid_sigma_m") == grid_sigma_m && same;
    return in.get<std::int32_t>("settings.grid_levels") == grid_levels && same;
  }
};

}  // namespace

std::string writeTileSearchFile(const std::filesystem::path& file, const MapTile& tile, const MapTileConfig& config) {
  BinaryWriter out;
  for (const char c : kMagic) out.put(c);
  out.put(kTileSearchFormatVersion);
  out.put(kByteOrderMark);
  Settings(tile.id(), tile.geometry(), config).write(out);
  out.put<std::uint64_t>(tile.inputPoints());
  tile.points().write(out);
  tile.grid().write(out);
  io::writeFileAtomically(file, out.bytes());
  return map::sha256Hex(out.bytes());
}

std::shared_ptr<const MapTile> readTileSearchFile(const std::filesystem::path& file, map::TileId id, const MapTileGeometry& geometry,
                                                  const MapTileConfig& config, const std::string& expected_sha256) {
  const auto start = std::chrono::steady_clock::now();
  const std::string bytes = io::readFile(file);
  if (!expected_sha256.empty()) {
    const std::string actual = map::sha256Hex(bytes);
    if (actual != expected_sha256)
      throw InputError(file.string() + ": checksum mismatch: map.json has search_sha256 " + expected_sha256 + ", the file has " + actual +
                       " (a damaged or replaced file: rebuild it with `rivermap-map index`)");
  }
  BinaryReader in(bytes, file.string());
  char magic[8];
  for (char& c : magic) c = in.get<char>("magic");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) in.fail("magic", "is not RIVMSRCH: not a rivermap tile search file");
  if (in.get<std::uint32_t>("format_version") != kTileSearchFormatVersion) return nullptr;
  if (in.get<std::uint32_t>("byte_order") != kByteOrderMark) return nullptr;  // written on another architecture
  if (!Settings(id, geometry, config).sameAs(in)) return nullptr;
  const auto input_points = in.get<std::uint64_t>("input_points");
  TilePointIndex points = TilePointIndex::read(in);
  TileLikelihoodGrid grid = TileLikelihoodGrid::read(in);
  if (!in.atEnd()) in.fail("grid", "is followed by unexpected bytes");
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return std::make_shared<const MapTile>(id, geometry, static_cast<std::size_t>(input_points), std::move(points), std::move(grid), load_s);
}

void storeTileSearch(const std::filesystem::path& folder, map::TileEntry& entry, const std::vector<Eigen::Vector3f>& points_map,
                     const MapTileGeometry& geometry, const MapTileConfig& config) {
  const MapTile tile(entry.id, points_map, geometry, config);
  entry.search = map::tileSearchPath(entry.id);
  entry.search_sha256 = writeTileSearchFile(folder / entry.search, tile, config);
}

LoadedTile loadMapTile(const std::filesystem::path& folder, const map::TileEntry& entry, const MapTileGeometry& geometry,
                       const MapTileConfig& config, bool verify_checksums) {
  using Clock = std::chrono::steady_clock;
  const auto since = [](Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); };
  LoadedTile loaded;
  auto start = Clock::now();
  if (!entry.search.empty()) {
    loaded.tile = readTileSearchFile(folder / entry.search, entry.id, geometry, config, verify_checksums ? entry.search_sha256 : std::string());
    loaded.read_s = since(start);
    if (loaded.tile) {
      loaded.stored = true;
      return loaded;
    }
    loaded.stale = true;
  }
  start = Clock::now();
  if (verify_checksums) map::verifyTile(folder, entry);
  const std::vector<Eigen::Vector3f> points = map::readTilePoints(folder, entry);
  loaded.read_s += since(start);
  start = Clock::now();
  loaded.tile = std::make_shared<const MapTile>(entry.id, points, geometry, config);
  loaded.build_s = since(start);
  return loaded;
}

void indexMapFolder(const std::filesystem::path& folder, const MapTileConfig& config,
                    const std::function<void(std::size_t, std::size_t)>& progress) {
  map::MapManifest manifest = map::readMapFolder(folder);
  const MapTileGeometry geometry = tileGeometryOf(manifest);
  for (std::size_t i = 0; i < manifest.tiles.size(); ++i) {
    map::TileEntry& entry = manifest.tiles[i];
    map::verifyTile(folder, entry);
    storeTileSearch(folder, entry, map::readTilePoints(folder, entry), geometry, config);
    if (progress) progress(i + 1, manifest.tiles.size());
  }
  map::writeMapManifest(folder / map::kManifestFile, manifest);
}

}  // namespace rivermap::map_store
