// The builder on the tiny river (the CTest fixtures of tests/mapping/CMakeLists.txt build the maps with
// rivermap-map): accuracy against the true surfaces, Autoware's metadata read as Autoware reads it, transient
// removal across two passes, rebuilds, and that an interrupted or failed build leaves the old map.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "server/mapping/box_index.hpp"
#include "server/mapping/map_accuracy.hpp"
#include "server/mapping/map_builder.hpp"
#include "server/mapping/map_folder_writer.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/sim/world_json.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::mapping {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::filesOf;

const fs::path kSurvey = RIVERMAP_MAPPING_TINY_SURVEY;      // tests/odometry's regression pass
const fs::path kAdjusted = RIVERMAP_MAPPING_TINY_ADJUSTED;  // and its least-squares trajectory
const fs::path kNavigation = RIVERMAP_MAPPING_TINY_NAVIGATION;
const fs::path kMaps = RIVERMAP_MAPPING_MAPS;

/// Every point of the map, with its tile.
std::vector<TilePoints> pointsOf(const fs::path& map_folder) {
  std::vector<TilePoints> tiles;
  for (const auto& t : map::readMapFolder(map_folder).tiles) tiles.push_back({t.id, map::readTilePoints(map_folder, t)});
  return tiles;
}

// ------------------------------------------------------------------------------------------------ accuracy

TEST(mapping_tiny, GroundTruthMapLiesOnTheTrueSurfaces) {
  const MapAccuracy a = evaluateMapFolder(kMaps / "tiny_gt");
  // Range noise is 3 cm sigma: a single return is 1.5 cm off in the median. Each map point averages the
  // ~100s of returns around it, so it lies within about a millimetre (measured: median 1.2 mm, p90 1.1 cm,
  // over 90k points; a plain voxel centroid gives 2.6 cm). The bounds leave room, and fail if the averaging
  // or the deskew breaks.
  EXPECT_GT(a.overall.stats.count, 60000u);
  EXPECT_LT(a.overall.stats.median_m, 0.005);
  EXPECT_LT(a.overall.stats.p90_m, 0.03);
  ASSERT_EQ(a.sections.size(), 5u);  // all, open_sky, short_cover, long_cover, monotonous_wall
  for (const auto& section : a.sections) EXPECT_LT(section.stats.median_m, 0.005) << section.name;
  EXPECT_EQ(a.tiles.size(), map::readMapFolder(kMaps / "tiny_gt").tiles.size());
  EXPECT_TRUE(a.notes.empty());
}

TEST(mapping_tiny, AdjustedTrajectoryMapCarriesItsPoseErrors) {
  const auto m = map::readMapFolder(kMaps / "tiny_adjusted");
  ASSERT_EQ(m.passes.size(), 1u);
  EXPECT_EQ(m.passes[0].trajectory, fs::weakly_canonical(kAdjusted).string());
  EXPECT_LT(m.passes[0].sweeps_used, m.passes[0].sweeps_total);  // the run starts at the first FIX baseline
  const MapAccuracy a = evaluateMapFolder(kMaps / "tiny_adjusted");
  // The product chain's map (from the least-squares trajectory of tests/odometry's regression run): measured
  // 2026-12-20 median 1.15 cm overall, p90 2.5 cm; by section 0.9 (open sky), 2.1 (short cover), 1.3 (long
  // cover), 0.6 cm (monotonous). Gated about 30 % above, so a trajectory or deskew regression of a few
  // millimetres fails.
  EXPECT_LT(a.overall.stats.median_m, 0.015);
  EXPECT_LT(a.overall.stats.p90_m, 0.033);
  for (const auto& section : a.sections) EXPECT_LT(section.stats.median_m, 0.027) << section.name;
}

// ------------------------------------------------------------------------------------ Autoware's metadata

/// pointcloud_map_metadata.yaml as autoware_map_loader reads it (load_pcd_metadata): a YAML map whose keys other
/// than x_resolution / y_resolution are PCD file names, each with a two-integer sequence (std::vector<int>);
/// the files are matched by their last path component against the .pcd files of pcd_paths_or_directory.
struct AutowareCell {
  int x = 0, y = 0;
};
struct AutowareMetadata {
  double x_resolution = 0, y_resolution = 0;
  std::map<std::string, AutowareCell> cells;
};

AutowareMetadata parseAutoware(const fs::path& file) {
  AutowareMetadata out;
  std::istringstream in(io::readFile(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(": ");
    EXPECT_NE(colon, std::string::npos) << line;
    const std::string key = line.substr(0, colon), value = line.substr(colon + 2);
    if (key == "x_resolution" || key == "y_resolution") {
      (key == "x_resolution" ? out.x_resolution : out.y_resolution) = std::stod(value);
      continue;
    }
    // "[<int>, <int>]": as<std::vector<int>>() accepts only integers.
    int x = 0, y = 0;
    char close = 0;
    std::size_t used = 0;
    EXPECT_EQ(value.front(), '[') << line;
    x = std::stoi(value.substr(1), &used);
    EXPECT_EQ(value.substr(1 + used, 2), ", ") << line;
    const std::string rest = value.substr(3 + used);
    y = std::stoi(rest, &used);
    close = rest[used];
    EXPECT_EQ(close, ']') << line;
    EXPECT_EQ(rest.size(), used + 1) << line;
    EXPECT_EQ(key.find('/'), std::string::npos) << "keys are file names, not paths: " << key;
    EXPECT_TRUE(out.cells.emplace(key, AutowareCell{x, y}).second) << "duplicate " << key;
  }
  return out;
}

TEST(mapping_tiny, AutowareMetadataDescribesEveryTileAndEveryPointIsInItsSquare) {
  for (const char* name : {"tiny_gt", "tiny_two_pass"}) {
    const fs::path folder = kMaps / name;
    const auto m = map::readMapFolder(folder);
    const AutowareMetadata meta = parseAutoware(folder / map::kAutowareMetadataFile);
    EXPECT_EQ(meta.x_resolution, m.tile_size_m);
    EXPECT_EQ(meta.y_resolution, m.tile_size_m);
    // The .pcd files Autoware would find in <map>/tiles (its directory iterator is not recursive).
    std::set<std::string> pcds;
    for (const auto& entry : fs::directory_iterator(folder / map::kTilesFolder))
      if (entry.path().extension() == ".pcd") pcds.insert(entry.path().filename().string());
    EXPECT_EQ(pcds.size(), meta.cells.size());
    ASSERT_EQ(meta.cells.size(), m.tiles.size());
    std::size_t points = 0;
    for (const auto& [file, cell] : meta.cells) {
      EXPECT_TRUE(pcds.count(file)) << file;
      const auto id = map::parseTileStem(fs::path(file).stem().string());
      ASSERT_TRUE(id) << file;
      const map::TileEntry* tile = m.findTile(*id);
      ASSERT_NE(tile, nullptr) << file;
      EXPECT_NO_THROW(map::verifyTile(folder, *tile));
      // Autoware's cell: [x, x + x_resolution) x [y, y + y_resolution).
      for (const auto& p : map::readTilePoints(folder, *tile)) {
        ASSERT_GE(p.x(), cell.x) << file;
        ASSERT_LT(p.x(), cell.x + meta.x_resolution) << file;
        ASSERT_GE(p.y(), cell.y) << file;
        ASSERT_LT(p.y(), cell.y + meta.y_resolution) << file;
        ++points;
      }
    }
    EXPECT_EQ(points, m.pointCount());
  }
}

TEST(mapping_tiny, OctomapTilesAreInTheTileFrameAndHoldTheMapPoints) {
  const fs::path folder = kMaps / "tiny_gt";
  const auto m = map::readMapFolder(folder);
  std::size_t points = 0, in_occupied_leaf = 0;
  for (const auto& t : m.tiles) {
    octomap::OcTree tree(0.1);
    ASSERT_TRUE(tree.readBinary((folder / t.bt).string())) << t.bt;
    EXPECT_DOUBLE_EQ(tree.getResolution(), m.build.octree_resolution_m);
    // Tile frame: the map frame less the tile's lower-left corner, so every leaf lies in [0, tile size)^2.
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      ASSERT_GE(it.getX(), 0.0);
      ASSERT_LT(it.getX(), m.tile_size_m);
      ASSERT_GE(it.getY(), 0.0);
      ASSERT_LT(it.getY(), m.tile_size_m);
    }
    const Eigen::Vector2d low = map::tileLowerLeft_m(t.id, m.tile_size_m);
    for (const auto& p : map::readTilePoints(folder, t)) {
      const octomap::OcTreeNode* node = tree.search(p.x() - low.x(), p.y() - low.y(), p.z());
      ++points;
      in_occupied_leaf += node && tree.isNodeOccupied(node);
    }
  }
  // Measured: 99 % (the rest sit on leaf boundaries next to an occupied leaf, or beyond the 40 m of the rays).
  EXPECT_GT(static_cast<double>(in_occupied_leaf), 0.9 * static_cast<double>(points));
}

// --------------------------------------------------------------------------------------- transient objects

TEST(mapping_tiny, BoatsGoneInTheLaterPassAreRemovedWallsStay) {
  std::vector<std::string> world_passes;
  const sim::World world = sim::readWorldJson(kSurvey.parent_path() / "world.json", &world_passes);
  ASSERT_EQ(world_passes, (std::vector<std::string>{"survey", "navigation"}));
  // The navigation pass is cut to its first 95 s (tests/mapping/CMakeLists.txt): it passes the moored boat
  // near x = 190 that has left by then, not the one near x = 365.
  std::vector<sim::Box> gone, walls;
  for (const auto& b : world.boxes) {
    if (b.surface == sim::SurfaceClass::kMooredBoat && b.passes == 1u && b.center_m.x() < 240.0) gone.push_back(b);
    if (b.surface == sim::SurfaceClass::kWall) walls.push_back(b);
  }
  ASSERT_FALSE(gone.empty());
  const BoxIndex gone_index(gone), wall_index(walls);
  const auto count_near = [](const std::vector<TilePoints>& tiles, const BoxIndex& index, double within_m) {
    std::size_t n = 0;
    for (const auto& t : tiles)
      for (const auto& p : t.points) n += index.distance_m(p.cast<double>(), 1.0) < within_m;
    return n;
  };
  const auto survey = pointsOf(kMaps / "tiny_gt"), both = pointsOf(kMaps / "tiny_two_pass");
  const std::size_t boat_survey = count_near(survey, gone_index, 0.1), boat_both = count_near(both, gone_index, 0.1);
  EXPECT_GT(boat_survey, 200u);  // measured: 456 points on the boat in the survey map
  EXPECT_LE(boat_both, boat_survey / 50) << boat_both << " of " << boat_survey << " boat points left";

  // Every wall point of the survey map still has a point of the two-pass map next to it (the navigation
  // pass's returns join the averages, so the points move by a millimetre or so).
  std::vector<Eigen::Vector3f> both_points;
  for (const auto& t : both) both_points.insert(both_points.end(), t.points.begin(), t.points.end());
  std::vector<sim::Box> near_boxes;
  for (const auto& p : both_points) {
    sim::Box b;
    b.center_m = p.cast<double>();
    b.half_extents_m = Eigen::Vector3d::Constant(1e-6);
    near_boxes.push_back(b);
  }
  const BoxIndex both_index(near_boxes, 1.0);
  std::size_t wall_points = 0, supported = 0;
  for (const auto& t : survey)
    for (const auto& p : t.points) {
      if (wall_index.distance_m(p.cast<double>(), 1.0) > 0.05) continue;
      ++wall_points;
      supported += both_index.distance_m(p.cast<double>(), 1.0) < 0.1;
    }
  EXPECT_GT(wall_points, 50000u);
  EXPECT_GE(static_cast<double>(supported), 0.995 * static_cast<double>(wall_points)) << supported << " of " << wall_points;
}

// --------------------------------------------------------------------------------------------- rebuilds

class mapping_tiny_rebuild : public test::TempDirTest {
 protected:
  /// A copy of the ground-truth map to rebuild over.
  fs::path copyOfGroundTruthMap() {
    const fs::path copy = path("map");
    fs::copy(kMaps / "tiny_gt", copy, fs::copy_options::recursive);
    return copy;
  }
};

TEST_F(mapping_tiny_rebuild, SameInputKeepsEveryFileAndVersion) {
  const fs::path folder = copyOfGroundTruthMap();
  const auto before = filesOf(folder);
  // 1 from a fresh build tree; more where the fixture map was rebuilt over an older one.
  const map::MapManifest manifest_before = map::readMapFolder(folder);
  const long long version_before = manifest_before.map_version;
  const MapBuildConfig config;
  const auto passes = openPasses({{kSurvey, "ground-truth"}}, config);
  const auto summary = writeMapFolder(folder, buildMap(passes, config));
  EXPECT_FALSE(summary.changed);
  EXPECT_EQ(summary.map_version, version_before);
  EXPECT_EQ(summary.tiles_unchanged, manifest_before.tiles.size());
  EXPECT_EQ(before.size(), 3 * manifest_before.tiles.size() + 2);  // PCD, .bt and .search per tile, map.json, the YAML
  EXPECT_EQ(filesOf(folder), before);  // byte for byte: the build is deterministic
}

TEST_F(mapping_tiny_rebuild, AChangedStretchOfTrajectoryBumpsOnlyTheTilesItSees) {
  const fs::path folder = copyOfGroundTruthMap();
  const auto old = map::readMapFolder(folder);
  // The true trajectory, raised by 3 cm during 4 s near the start of the survey (x ~ 355-365). The file is
  // edited as text: every other line stays byte for byte (rewriting it through readTum / writeTum would round
  // the quaternions, which changes every tile a little).
  std::istringstream in(io::readFile(kSurvey / "ground_truth/T_map_vlp32c.tum"));
  std::string text, line;
  std::vector<Eigen::Vector2d> moved;
  double first_stamp = -1.0;
  while (std::getline(in, line)) {
    double t = 0, x = 0, y = 0, z = 0;
    if (line.empty() || line[0] == '#' || std::sscanf(line.c_str(), "%lf %lf %lf %lf", &t, &x, &y, &z) != 4) {
      text += line + "\n";
      continue;
    }
    if (first_stamp < 0) first_stamp = t;
    if (t >= first_stamp + 2.0 && t <= first_stamp + 6.0) {
      std::istringstream fields(line);
      std::string stamp, xs, ys, zs, rest;
      fields >> stamp >> xs >> ys >> zs;
      std::getline(fields, rest);
      char raised[32];
      std::snprintf(raised, sizeof raised, "%.4f", z + 0.03);
      line = stamp + " " + xs + " " + ys + " " + raised + rest;
      moved.emplace_back(x, y);
    }
    text += line + "\n";
  }
  ASSERT_GT(moved.size(), 30u);
  io::writeFileAtomically(path("raised.tum"), text);
  const MapBuildConfig config;
  const auto summary = writeMapFolder(folder, buildMap(openPasses({{kSurvey, path("raised.tum").string()}}, config), config));
  EXPECT_TRUE(summary.changed);
  EXPECT_EQ(summary.map_version, old.map_version + 1);
  EXPECT_GT(summary.tiles_changed, 0u);
  EXPECT_GT(summary.tiles_unchanged, 0u);
  const auto now = map::readMapFolder(folder);
  ASSERT_EQ(now.tiles.size(), old.tiles.size());
  for (const auto& t : now.tiles) {
    // A tile more than the map's max range (80 m) from every moved pose cannot have changed.
    const Eigen::Vector2d low = map::tileLowerLeft_m(t.id, now.tile_size_m);
    double nearest = 1e9;
    for (const auto& p : moved) {
      const Eigen::Vector2d q = p.cwiseMax(low).cwiseMin(low + Eigen::Vector2d::Constant(now.tile_size_m));
      nearest = std::min(nearest, (q - p).norm());
    }
    const map::TileEntry* before = old.findTile(t.id);
    ASSERT_NE(before, nullptr);
    const bool same = before->pcd_sha256 == t.pcd_sha256 && before->bt_sha256 == t.bt_sha256;
    EXPECT_EQ(t.version, same ? before->version : before->version + 1) << map::tileStem(t.id);
    if (nearest > 80.0 + 1.0) {
      EXPECT_TRUE(same) << map::tileStem(t.id) << " is " << nearest << " m from the change";
    }
  }
  EXPECT_EQ(now.passes[0].trajectory, fs::weakly_canonical(path("raised.tum")).string());
}

/// Folder `pass` that looks like the tiny survey (symlinks) but whose sweep `broken` is not a PCD file.
fs::path passWithBrokenSweep(const fs::path& dir, std::size_t broken) {
  const fs::path pass = dir / "survey";
  fs::create_directories(pass / "lidar");
  for (const char* name : {"manifest.json", "gnss", "ground_truth", "labels.csv"}) fs::create_symlink(kSurvey / name, pass / name);
  fs::create_symlink(kSurvey / "lidar/vlp16", pass / "lidar/vlp16");
  fs::create_symlink(kSurvey.parent_path() / "world.json", dir / "world.json");
  fs::create_directories(pass / "lidar/vlp32c");
  for (const auto& entry : fs::directory_iterator(kSurvey / "lidar/vlp32c"))
    fs::create_symlink(entry.path(), pass / "lidar/vlp32c" / entry.path().filename());
  char name[16];
  std::snprintf(name, sizeof name, "%06zu.pcd", broken);
  fs::remove(pass / "lidar/vlp32c" / name);
  std::ofstream(pass / "lidar/vlp32c" / name) << "not a point cloud\n";
  return pass;
}

TEST_F(mapping_tiny_rebuild, AFailedBuildLeavesTheOldMap) {
  const fs::path folder = copyOfGroundTruthMap();
  const auto before = filesOf(folder);
  const fs::path pass = passWithBrokenSweep(path("broken"), 100);
  const MapBuildConfig config;
  const std::string error = errorOf([&] { writeMapFolder(folder, buildMap(openPasses({{pass, "ground-truth"}}, config), config)); });
  EXPECT_CONTAINS(error, "000100.pcd");
  EXPECT_EQ(filesOf(folder), before);
  for (const auto& entry : fs::directory_iterator(path("")))
    EXPECT_EQ(entry.path().filename().string().find(".partial-"), std::string::npos) << entry.path();
}

TEST_F(mapping_tiny_rebuild, AKilledBuildLeavesTheOldMap) {
  const fs::path folder = copyOfGroundTruthMap();
  const auto before = filesOf(folder);
  // A rebuild that would change every tile (another voxel size), killed while it writes or just before.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string bin = std::string(RIVERMAP_BIN_DIR) + "/rivermap-map", pass = kSurvey.string() + ":ground-truth";
    ::execl(bin.c_str(), bin.c_str(), "build", "-q", "--pass", pass.c_str(), "--voxel", "0.2", "-o", folder.c_str(), nullptr);
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the build finished before it was killed";
  EXPECT_EQ(filesOf(folder), before);
  EXPECT_NO_THROW(map::readMapFolder(folder));
}

}  // namespace
}  // namespace rivermap::mapping
