#include "server/mapping/map_accuracy.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap::mapping {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSections[] = {"all", "open_sky", "short_cover", "long_cover", "monotonous_wall", "unlabelled"};

/// The world's boxes present in any of `pass_names`.
std::vector<sim::Box> boxesOfPasses(const sim::World& world, const std::vector<std::string>& world_passes,
                                    const std::vector<std::string>& pass_names, const fs::path& world_file) {
  sim::PassMask mask = 0;
  for (const auto& name : pass_names) {
    const auto it = std::find(world_passes.begin(), world_passes.end(), name);
    if (it == world_passes.end()) {
      std::string have;
      for (const auto& w : world_passes) have += " " + w;
      throw InputError(world_file.string() + ": field passes: the map's pass '" + name + "' is not among the world's (" +
                       have + " )");
    }
    mask |= sim::PassMask{1} << static_cast<int>(it - world_passes.begin());
  }
  std::vector<sim::Box> boxes;
  for (const auto& b : world.boxes)
    if (b.passes & mask) boxes.push_back(b);
  return boxes;
}

/// Labels and poses of every pass that still has them; what is missing goes to `notes`.
SectionLookup sectionsOf(const map::MapManifest& manifest, std::vector<std::string>& notes) {
  SectionLookup lookup;
  for (const auto& p : manifest.passes) {
    try {
      const auto pass = dataset::PassDataset::open(p.folder);
      if (pass.manifest().labels.empty()) {
        notes.push_back("pass " + p.pass + ": no labels.csv, its points are unlabelled");
        continue;
      }
      const auto& lidar = pass.manifest().lidar(manifest.build.lidar);
      const Trajectory poses = !lidar.ground_truth.empty() ? pass.lidarGroundTruth(lidar.name)
                               : p.trajectory != "ground-truth" ? io::readTum(p.trajectory)
                                                                : Trajectory{};
      lookup.add(poses, pass.labels());
    } catch (const InputError& error) {
      notes.push_back("pass " + p.pass + ": no section labels (" + std::string(error.what()) + ")");
    }
  }
  return lookup;
}

nlohmann::json statsJson(const DistanceStats& s) {
  return {{"points", s.count}, {"mean_m", s.mean_m}, {"median_m", s.median_m}, {"p90_m", s.p90_m},
          {"max_m", s.max_m}, {"beyond_cap", s.beyond}};
}

}  // namespace

DistanceStats distanceStats(std::vector<double>& d, double cap_m) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  double sum = 0.0;
  for (const double v : d) {
    sum += v;
    s.max_m = std::max(s.max_m, v);
    if (v >= cap_m) ++s.beyond;
  }
  s.mean_m = sum / static_cast<double>(d.size());
  const auto at = [&](double q) {
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(d.size() - 1) + 0.5);
    std::nth_element(d.begin(), d.begin() + k, d.end());
    return d[static_cast<std::size_t>(k)];
  };
  s.median_m = at(0.5);
  s.p90_m = at(0.9);
  return s;
}

MapAccuracy scoreMap(const std::vector<TilePoints>& tiles, const BoxIndex& boxes, const SectionLookup& sections) {
  MapAccuracy out;
  out.boxes = boxes.size();
  std::map<std::string, std::vector<double>> by_section;
  std::vector<double> all, tile_distances;
  for (const auto& tile : tiles) {
    tile_distances.clear();
    for (const auto& point : tile.points) {
      const Eigen::Vector3d p = point.cast<double>();
      const double d = boxes.distance_m(p, kAccuracyCap_m);
      tile_distances.push_back(d);
      all.push_back(d);
      if (sections.empty()) continue;
      const auto label = sections.labelNear(p.head<2>(), kSectionReach_m);
      if (!label) {
        by_section["unlabelled"].push_back(d);
        continue;
      }
      by_section[std::string(toString(label->cover))].push_back(d);
      if (label->monotonous_wall) by_section["monotonous_wall"].push_back(d);
    }
    out.tiles.push_back({map::tileStem(tile.id), distanceStats(tile_distances, kAccuracyCap_m)});
  }
  if (!sections.empty()) by_section["all"] = all;
  out.overall = {"all", distanceStats(all, kAccuracyCap_m)};
  for (const char* name : kSections) {
    auto it = by_section.find(name);
    if (it != by_section.end()) out.sections.push_back({name, distanceStats(it->second, kAccuracyCap_m)});
  }
  return out;
}

MapAccuracy evaluateMapFolder(const fs::path& map_folder, const fs::path& world_json) {
  const map::MapManifest manifest = map::readMapFolder(map_folder);
  fs::path world_file = world_json;
  if (world_file.empty()) {
    if (manifest.passes.empty()) throw InputError((map_folder / map::kManifestFile).string() + ": no passes; give the world file");
    const fs::path pass_folder = manifest.passes.front().folder;
    const auto pass = dataset::readManifest(pass_folder / "manifest.json");
    if (pass.world.empty())
      throw InputError((pass_folder / "manifest.json").string() + ": field world is empty (a real recording has no true "
                       "surfaces); give --world");
    world_file = pass_folder / pass.world;
  }
  std::vector<std::string> world_passes;
  const sim::World world = sim::readWorldJson(world_file, &world_passes);
  std::vector<std::string> pass_names;
  for (const auto& p : manifest.passes) pass_names.push_back(p.pass);
  const BoxIndex boxes(boxesOfPasses(world, world_passes, pass_names, world_file));

  std::vector<TilePoints> tiles;
  for (const auto& tile : manifest.tiles) {
    map::verifyTile(map_folder, tile);
    tiles.push_back({tile.id, map::readTilePoints(map_folder, tile)});
  }
  std::vector<std::string> notes;
  const SectionLookup sections = sectionsOf(manifest, notes);
  MapAccuracy out = scoreMap(tiles, boxes, sections);
  out.notes = std::move(notes);
  return out;
}

std::string accuracyTable(const MapAccuracy& a, std::size_t max_tiles) {
  std::string text;
  char line[160];
  const auto row = [&](const MapAccuracy::Row& r) {
    std::snprintf(line, sizeof line, "%-18s %9zu %9.4f %9.4f %9.4f %9.3f\n", r.name.c_str(), r.stats.count, r.stats.mean_m,
                  r.stats.median_m, r.stats.p90_m, r.stats.max_m);
    text += line;
  };
  std::snprintf(line, sizeof line, "%-18s %9s %9s %9s %9s %9s   (distance to the nearest true surface [m], %zu boxes)\n",
                "section", "points", "mean", "median", "p90", "max", a.boxes);
  text += line;
  if (a.sections.empty()) row(a.overall);
  for (const auto& r : a.sections) row(r);
  std::snprintf(line, sizeof line, "%-18s %9s %9s %9s %9s %9s\n", "tile", "points", "mean", "median", "p90", "max");
  text += line;
  const std::size_t n = max_tiles == 0 ? a.tiles.size() : std::min(max_tiles, a.tiles.size());
  for (std::size_t i = 0; i < n; ++i) row(a.tiles[i]);
  if (n < a.tiles.size()) text += "(" + std::to_string(a.tiles.size() - n) + " more tiles: --tiles 0 lists all)\n";
  for (const auto& note : a.notes) text += "note: " + note + "\n";
  return text;
}

void writeAccuracyJson(const fs::path& path, const MapAccuracy& a) {
  nlohmann::json sections = nlohmann::json::object(), tiles = nlohmann::json::object();
  for (const auto& r : a.sections) sections[r.name] = statsJson(r.stats);
  for (const auto& r : a.tiles) tiles[r.name] = statsJson(r.stats);
  const nlohmann::json root = {{"overall", statsJson(a.overall.stats)}, {"sections", sections}, {"tiles", tiles},
                               {"boxes", a.boxes}, {"cap_m", kAccuracyCap_m}, {"notes", a.notes}};
  io::writeFileAtomically(path, root.dump(2) + "\n");
}

}  // namespace rivermap::mapping
