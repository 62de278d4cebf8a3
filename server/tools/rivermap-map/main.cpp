// rivermap-map: base maps from survey passes (build), their accuracy against the simulator's true surfaces
// (accuracy), what a map folder holds (info), and the relocalizer's stored search structures (index). docs/map-format.md describes the folder.
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "server/map_store/tile_search_file.hpp"
#include "server/mapping/map_accuracy.hpp"
#include "server/mapping/map_builder.hpp"
#include "server/mapping/map_folder_writer.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/text_fields.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"

namespace {

namespace mapping = rivermap::mapping;
namespace fs = std::filesystem;

constexpr const char* kDescription =
    "rivermap-map: tiled base maps of a river from survey passes (docs/map-format.md).\n"
    "  build     passes + trajectories -> a map folder (PCD + OctoMap .bt per tile, Autoware metadata, map.json)\n"
    "  accuracy  distance of the map's points to the simulator's true surfaces, overall, per section and tile\n"
    "  info      what a map folder holds; --verify checks every tile's SHA-256\n"
    "  index     (re)writes every tile's search structures (tiles/*.search) for a map built without them\n"
    "Exit status: 0 on success, 1 for bad input (the message names the file or option), 2 for a bad command line.";

constexpr const char* kBuildFooter =
    "\nWhat the build does, in order:\n"
    "  1. each sweep of each pass (in time order) is moved into the map frame with the trajectory, each return with\n"
    "     the pose at its own firing time (deskew; poses interpolated between the trajectory's samples). Sweeps the\n"
    "     trajectory does not cover (gap >= 0.25 s) are skipped; a trajectory covering under half of them is refused.\n"
    "  2. returns within [water + band min, water + band max] of their pass are kept (1.5-6 m: walls, piers, wall\n"
    "     tops, the first storeys behind them, bridge decks; no water; the paper keeps 1.5-2.5 m), between\n"
    "     --min-range and --max-range of the sensor. Each pass's water level is the manifest's gauge value,\n"
    "     checked against the level measured from about 150 of its sweeps (the water plane below the LiDAR at the\n"
    "     trajectory's height) and replaced by it when they differ by more than 5 cm (map.json records both).\n"
    "  3. one point per --voxel: the mean of the returns of the neighbouring voxels within --smoothing of its\n"
    "     centroid (averages the range noise without the bias voxel faces give a plain centroid); voxels with\n"
    "     fewer than --min-points returns are spikes or mixed pixels and dropped.\n"
    "  4. OctoMap trees (--octree-resolution) of the band widened by 0.5 m: every sweep's returns as hits, every\n"
    "     --octree-step-th sweep's rays (<= --octree-range) as free space, passes in time order. A map point whose\n"
    "     leaf ends below --free-probability occupancy, with no occupied leaf next to it, was seen free later (a\n"
    "     boat that left) and is dropped. The trees become the tiles' .bt files.\n"
    "  5. points are cut into --tile-size squares on the map axes and written to OUT through a temporary folder that\n"
    "     replaces OUT in one rename: a tile keeps its version when unchanged, changed tiles get version + 1. Each\n"
    "     tile also gets the relocalizer's search structures (tiles/*.search, with the server's default settings),\n"
    "     so that the server reads them instead of building them while a boat waits.\n"
    "Example: rivermap-map build --pass out/demo/survey:out/demo/survey_adjusted.tum -o out/demo/map\n";

struct BuildOptions {
  std::vector<std::string> passes;
  std::string trajectory;
  std::string out;
  std::string band = "1.5:6.0";
  bool quiet = false;
  bool keep_transients = false;
  mapping::MapBuildConfig config;
};

void parseBand(const std::string& text, mapping::MapBuildConfig& config) {
  const auto fields = rivermap::io::splitFields(text, ':');
  if (fields.size() != 2)
    throw rivermap::InputError("--band '" + text + "': expected MIN:MAX in metres above the water, e.g. 1.5:2.5");
  config.band_min_m = rivermap::io::parseDouble(fields[0], "--band '" + text + "'", "MIN");
  config.band_max_m = rivermap::io::parseDouble(fields[1], "--band '" + text + "'", "MAX");
  if (config.band_min_m >= config.band_max_m)
    throw rivermap::InputError("--band '" + text + "': MIN must be below MAX");
}

/// Prints a line per pass every 5 % (and at the end) on stderr.
mapping::BuildProgress progressPrinter(bool quiet) {
  if (quiet) return {};
  return [last = std::string(), last_step = -1](const std::string& what, std::size_t done, std::size_t total) mutable {
    const int step = static_cast<int>(20 * done / std::max<std::size_t>(1, total));
    if (what == last && step == last_step && done != total) return;
    if (what != last) last_step = -1;
    if (step == last_step) return;
    last = what, last_step = step;
    std::fprintf(stderr, "  %-18s %3d %% (%zu / %zu)\n", what.c_str(), 5 * step, done, total);
  };
}

int runBuild(BuildOptions& o) {
  mallopt(M_MMAP_THRESHOLD, 256 * 1024 * 1024);  // keep sweep buffers in the heap between frames
  mallopt(M_TRIM_THRESHOLD, 512 * 1024 * 1024);
  parseBand(o.band, o.config);
  o.config.transient.enabled = !o.keep_transients;
  mapping::validate(o.config);
  std::vector<mapping::PassInput> inputs;
  for (const auto& spec : o.passes) inputs.push_back(mapping::parsePassSpec(spec, o.trajectory));
  const auto passes = mapping::openPasses(inputs, o.config);
  mapping::checkOutputFolder(o.out, passes.front().dataset().manifest().projection);  // refuse before the long part
  const auto built = mapping::buildMap(passes, o.config, progressPrinter(o.quiet));
  const auto summary = mapping::writeMapFolder(o.out, built);
  const auto& s = built.stats;
  std::printf("map %s: version %lld%s, %zu tiles (%zu new, %zu changed, %zu unchanged, %zu removed), %zu points, %.1f MB\n",
              o.out.c_str(), summary.map_version, summary.changed ? "" : " (nothing changed, folder untouched)",
              built.tiles.size(), summary.tiles_added, summary.tiles_changed, summary.tiles_unchanged, summary.tiles_removed,
              s.map_points, static_cast<double>(summary.bytes) / 1e6);
  std::printf("sweeps %zu of %zu, returns %zu (valid %zu, in band %zu), voxels %zu (sparse %zu, transient %zu)\n",
              s.sweeps_used, s.sweeps_total, s.returns, s.returns_valid, s.returns_in_band, s.voxels, s.voxels_sparse,
              o.config.transient.enabled ? s.voxels_transient : s.voxels_transient_candidates);
  std::printf("octree: %zu sweeps, %zu rays, %zu trees, %zu leaves, %.0f MB; time %.1f s (sweeps %.1f s, octree %.1f s)\n",
              s.occupancy.sweeps, s.occupancy.rays, s.occupancy.trees, s.occupancy.leaves,
              static_cast<double>(s.occupancy.memory_bytes) / 1e6, s.seconds_total, s.seconds_reading, s.seconds_occupancy);
  return 0;
}

int runAccuracy(const std::string& map, const std::string& world, const std::string& json, std::size_t tiles) {
  const auto accuracy = mapping::evaluateMapFolder(map, world);
  std::fputs(mapping::accuracyTable(accuracy, tiles).c_str(), stdout);
  if (!json.empty()) mapping::writeAccuracyJson(json, accuracy);
  return 0;
}

int runInfo(const std::string& map, bool verify) {
  const auto m = rivermap::map::readMapFolder(map);
  std::printf("map %s: version %lld, built %s, %zu tiles of %.0f m, %zu points, voxel %.3f m\n", map.c_str(),
              m.map_version, m.built_utc.c_str(), m.tiles.size(), m.tile_size_m, m.pointCount(), m.voxel_size_m);
  std::printf("band %.2f..%.2f m above the water (map z %.3f..%.3f m)\n", m.band.above_water_min_m,
              m.band.above_water_max_m, m.band.map_z_min_m, m.band.map_z_max_m);
  for (const auto& p : m.passes)
    std::printf("pass %s (%s, %s): water %.3f m (%s; gauge %.3f m), %zu / %zu sweeps, trajectory %s, GNSS fix %.1f %% float %.1f %% none %.1f %%\n",
                p.pass.c_str(), p.scenario.c_str(), p.start_utc.c_str(), p.water_level_m, p.water_level_source.c_str(),
                p.gauge_water_level_m, p.sweeps_used, p.sweeps_total,
                p.trajectory.c_str(), 100 * p.gnss.fixed, 100 * p.gnss.float_, 100 * p.gnss.none);
  for (const auto& u : m.updates) {  // the fleet's changes a server applied (docs/service.md, Map updates)
    std::string tiles, boats;
    for (const auto& id : u.tiles) tiles += (tiles.empty() ? "" : " ") + rivermap::map::tileStem(id);
    for (const auto& b : u.boats) boats += (boats.empty() ? "" : ", ") + b;
    std::printf("update v%lld (%s): %s, %zu voxels, %zu points added, %zu removed, in %s; seen by %s on %zu days (%s .. %s), %zu votes for, %zu against\n",
                u.map_version, u.applied_utc.c_str(), u.kind.c_str(), u.voxels, u.points_added, u.points_removed, tiles.c_str(),
                boats.c_str(), u.days.size(), u.first_seen_utc.c_str(), u.last_seen_utc.c_str(), u.votes_changed, u.votes_same);
  }
  std::size_t searchable = 0;
  for (const auto& t : m.tiles) {
    if (verify) rivermap::map::verifyTile(map, t);
    if (verify && !t.search.empty() && rivermap::map::sha256FileHex(fs::path(map) / t.search) != t.search_sha256)
      throw rivermap::InputError((fs::path(map) / t.search).string() + ": checksum mismatch with map.json's search_sha256 (rebuild it: rivermap-map index)");
    searchable += t.search.empty() ? 0 : 1;
    std::printf("%-16s v%-4lld %8zu points  x %.1f..%.1f  y %.1f..%.1f  z %.2f..%.2f%s\n", rivermap::map::tileStem(t.id).c_str(),
                t.version, t.points, t.bounds_min_m.x(), t.bounds_max_m.x(), t.bounds_min_m.y(), t.bounds_max_m.y(),
                t.bounds_min_m.z(), t.bounds_max_m.z(), t.search.empty() ? "" : "  +search");
  }
  std::printf("%zu of %zu tiles have stored search structures%s\n", searchable, m.tiles.size(),
              searchable < m.tiles.size() ? " (the server builds the others on first use; rivermap-map index stores them)" : "");
  if (verify) std::printf("all %zu tiles match their SHA-256\n", m.tiles.size());
  return 0;
}

int runIndex(const std::string& map, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  std::size_t tiles = 0;
  rivermap::map_store::indexMapFolder(map, rivermap::map_store::MapTileConfig{}, [&](std::size_t done, std::size_t total) {
    tiles = total;
    if (!quiet && (done == total || done % 10 == 0)) std::fprintf(stderr, "  search structures %zu / %zu tiles\n", done, total);
  });
  std::printf("map %s: search structures of %zu tiles written (%.1f s); map.json lists them with their SHA-256\n", map.c_str(), tiles,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription};
  app.require_subcommand(1);

  BuildOptions b;
  auto& c = b.config;
  CLI::App* build = app.add_subcommand("build", "build (or rebuild) a map folder from survey passes");
  build->footer(kBuildFooter);
  build->add_option("--pass", b.passes,
                    "DIR:TRAJ: a pass folder and the TUM trajectory of its LiDAR (T_map_lidar at the sweep stamps, e.g. "
                    "rivermap-odometry DIR --adjusted TRAJ), or DIR:ground-truth; repeat for more passes")
      ->required();
  build->add_option("--trajectory", b.trajectory, "for --pass DIR without ':TRAJ': 'ground-truth' (the pass's own truth)")
      ->check(CLI::IsMember({"ground-truth"}));
  build->add_option("-o,--out", b.out, "map folder to write (replaced as a whole; an existing map is updated)")->required();
  build->add_option("--tile-size", c.tile_size_m,
                    "tile edge [m], whole metres: a 50 m tile holds a few 10k points of a river's walls, and a 40 m "
                    "relocalization radius touches 4-9 tiles")->capture_default_str();
  build->add_option("--voxel", c.voxel_size_m, "downsampling voxel [m]; one point per voxel")->capture_default_str();
  build->add_option("--smoothing", c.smoothing_radius_m,
                    "a point is the mean of the returns of neighbouring voxels this near [m] (0: plain centroid)")
      ->capture_default_str();
  build->add_option("--band", b.band, "MIN:MAX kept height above each pass's water level [m] (the paper's: 1.5:2.5)")
      ->capture_default_str();
  build->add_option("--lidar", c.lidar, "LiDAR of the passes (default: each pass's first, the horizontal VLP-32C in the simulator)");
  build->add_option("--min-range", c.min_range_m, "drop returns closer than this [m] (the boat itself)")->capture_default_str();
  build->add_option("--max-range", c.max_range_m, "drop returns farther than this [m] (angular pose error grows with range)")
      ->capture_default_str();
  build->add_option("--min-points", c.min_points_per_voxel, "drop voxels with fewer returns (spikes)")->capture_default_str();
  build->add_option("--octree-resolution", c.transient.resolution_m, "OctoMap leaf size [m] (also of the .bt files)")
      ->capture_default_str();
  build->add_option("--octree-step", c.transient.sweep_step, "cast the rays of every n-th sweep (time; see docs/map-format.md)")
      ->capture_default_str();
  build->add_option("--octree-range", c.transient.max_range_m,
                    "cast rays up to this range [m]; longer ones graze walls and would clear them")->capture_default_str();
  build->add_option("--free-probability", c.transient.free_probability,
                    "drop a map point whose OctoMap voxel ends below this occupancy (seen free later)")->capture_default_str();
  build->add_flag("--keep-transients", b.keep_transients, "drop nothing as transient (the .bt files are still written)");
  build->add_flag("-q,--quiet", b.quiet, "no progress lines on stderr");

  std::string map, world, json;
  std::size_t tiles = 0;
  CLI::App* accuracy = app.add_subcommand("accuracy", "distance of the map's points to the simulator's true surfaces");
  accuracy->footer(
      "\nEach map point's error is its distance to the nearest surface of the boxes in world.json that exist in the\n"
      "map's passes (0 on a surface; inside a box counts as much as in front of it). Sections: the label of the\n"
      "pass pose nearest to the point (map x/y), so a place under the expressway is long_cover however it was seen;\n"
      "monotonous_wall overlaps the cover kinds. Points with no surface within 5 m count as 5 m.\n");
  accuracy->add_option("map", map, "map folder")->required();
  accuracy->add_option("--world", world, "world.json (default: the 'world' of the first pass's manifest)");
  accuracy->add_option("--json", json, "also write the report as JSON");
  accuracy->add_option("--tiles", tiles, "list at most this many tiles (0: all)")->capture_default_str();

  bool verify = false;
  CLI::App* info = app.add_subcommand("info", "what a map folder holds");
  info->add_option("map", map, "map folder")->required();
  info->add_flag("--verify", verify, "recompute every tile file's SHA-256 (PCD, .bt, stored search structures) and compare it with map.json");

  CLI::App* index = app.add_subcommand("index", "write every tile's search structures (tiles/*.search) into a map folder");
  index->footer(
      "\nThe relocalizer's search structures of each tile (the point index with plane normals and the likelihood\n"
      "pyramid, docs/map-format.md) are built from the tile's points, with the server's default settings, written\n"
      "beside its PCD and listed in map.json with their SHA-256. `build` does this already; `index` is for maps built\n"
      "before it did. A server whose settings differ builds its own when it loads a tile (as for a map without them).\n"
      "Example: rivermap-map index out/demo/map\n");
  std::string index_map;
  bool index_quiet = false;
  index->add_option("map", index_map, "map folder")->required();
  index->add_flag("-q,--quiet", index_quiet, "no progress on stderr");

  CLI11_PARSE(app, argc, argv);
  try {
    if (build->parsed()) return runBuild(b);
    if (accuracy->parsed()) return runAccuracy(map, world, json, tiles);
    if (index->parsed()) return runIndex(index_map, index_quiet);
    return runInfo(map, verify);
  } catch (const rivermap::InputError& error) {
    std::fprintf(stderr, "rivermap-map: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-map: %s\n", error.what());
    return 1;
  }
}
