// The map kept current by the fleet, end to end over real DDS (tests/service/CMakeLists.txt, service_map_update_*):
// three boats sail tiny's navigation pass on 2023-08-30 and its next-day pass on 2023-08-31 (tiny_two_days.json:
// nothing moved overnight) against the server's own copy of the product map with --apply-map-changes; a third
// run sails on the version that wrote. Judged against the simulator's world (world.json: which moored boats are
// in which pass) and the survey's map the copy was made of.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <stdexcept>

#include "shared/io/atomic_file.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap {
namespace {

namespace fs = std::filesystem;

/// Whether the map-axes box [min_m, max_m] meets the world box grown by margin_m.
bool meets(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m, const sim::Box& box, double margin_m) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    const Eigen::Vector3d p = box.center_m + R * box.half_extents_m.cwiseProduct(sign);
    low = low.cwiseMin(p), high = high.cwiseMax(p);
  }
  return ((min_m.array() <= high.array() + margin_m) && (max_m.array() >= low.array() - margin_m)).all();
}

/// "stopped: N answered (K ok)" of a server log.
std::pair<int, int> answeredAndOk(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(R"(stopped: (\d+) answered \((\d+) ok\))"))) return {-1, -1};
  return {std::stoi(m[1]), std::stoi(m[2])};
}

class service_FleetMapUpdate : public ::testing::Test {
 protected:
  // What cannot be read fails every test (a failure in SetUpTestSuite would only skip them).
  static void SetUpTestSuite() {
    try {
      const char* build = std::getenv("RIVERMAP_BUILD_DIR");
      if (!build) throw std::runtime_error("RIVERMAP_BUILD_DIR not set (ctest sets it)");
      folder_ = fs::path(build) / "tests/service/map_update";
      survey_map_ = map::readMapFolder(fs::path(build) / "tests/service/tiny_map");
      updated_map_ = map::readMapFolder(folder_ / "map");
      std::vector<std::string> passes;
      world_ = sim::readWorldJson(folder_ / "passes/world.json", &passes);
      if (passes != std::vector<std::string>{"survey", "navigation", "navigation-day2"})
        throw std::runtime_error("passes/world.json: not tiny_two_days' three passes");
    } catch (const std::exception& error) {
      load_error_ = error.what();
    }
  }
  void SetUp() override { ASSERT_TRUE(load_error_.empty()) << load_error_; }
  static std::string log(const std::string& day) { return io::readFile(folder_ / day / "server.log"); }

  static fs::path folder_;
  static map::MapManifest survey_map_, updated_map_;
  static sim::World world_;
  static std::string load_error_;
};

fs::path service_FleetMapUpdate::folder_;
map::MapManifest service_FleetMapUpdate::survey_map_, service_FleetMapUpdate::updated_map_;
sim::World service_FleetMapUpdate::world_;
std::string service_FleetMapUpdate::load_error_;

TEST_F(service_FleetMapUpdate, OneDayOfThreeBoatsWritesNothing) {
  const std::string day1 = log("day1");
  EXPECT_EQ(day1.find("written"), std::string::npos) << day1;
  EXPECT_NE(day1.find("(version 1,"), std::string::npos) << day1;
  EXPECT_GT(answeredAndOk(day1).second, 60);
}

// Measured 2026-12-21 over four runs: version 2 with three changes, two moored boats gone (16-17 voxels /
// 423-433 points, 10-16 voxels / 240-342 points removed) and one that came (21-24 voxels, 251-284 points
// added); in one run also a 5-voxel addition (16 points) on the cabin roof of a boat moored in every pass,
// which the survey's map lacks (a true surface: why the survey missed it was not examined); 16-18 smaller
// pending ones left (4-9 voxels, one of 32-51).
TEST_F(service_FleetMapUpdate, TwoDaysMakeTheMooredBoatsThatCameOrWentTheNextVersion) {
  EXPECT_EQ(updated_map_.map_version, survey_map_.map_version + 1);
  EXPECT_NE(log("day2").find("map version 2 written"), std::string::npos);
  ASSERT_GE(updated_map_.updates.size(), 2u);
  std::size_t at_changed_boats = 0;
  for (const auto& update : updated_map_.updates) {
    EXPECT_EQ(update.map_version, 2);
    EXPECT_EQ(update.boats, (std::vector<std::string>{"boat-1", "boat-2", "boat-3"}));
    EXPECT_EQ(update.days, (std::vector<std::string>{"2023-08-30", "2023-08-31"}));
    const bool removed = update.kind == "removed";
    bool changed_boat = false, true_surface = false;
    for (const auto& box : world_.boxes) {
      if (!meets(update.min_m, update.max_m, box, 0.5)) continue;
      const bool in_survey = box.passes & 1u, in_navigation = box.passes & 2u;
      // Removed: where the survey had a moored boat the navigation has not; added: on what the navigation has.
      changed_boat = changed_boat || (box.surface == sim::SurfaceClass::kMooredBoat && in_survey != in_navigation &&
                                      in_survey == removed);
      true_surface = true_surface || in_navigation;
    }
    if (removed) EXPECT_TRUE(changed_boat) << "removed where no moored boat went: (" << update.min_m.transpose() << ")";
    else EXPECT_TRUE(true_surface) << "added where the navigation pass has nothing: (" << update.min_m.transpose() << ")";
    if (changed_boat) {
      ++at_changed_boats;
      EXPECT_GE(update.voxels, 8u) << "measured 10-24: whole boats, not the 4-voxel fragments of a change";
    }
    std::printf("update: %s, %zu voxels, %zu points added, %zu removed%s\n", update.kind.c_str(), update.voxels,
                update.points_added, update.points_removed, changed_boat ? ", a moored boat that came or went" : "");
  }
  EXPECT_GE(at_changed_boats, 2u);
}

TEST_F(service_FleetMapUpdate, TilesOutsideTheChangesAreTheSurveyMapsByteForByte) {
  std::set<map::TileId> changed;
  for (const auto& update : updated_map_.updates) changed.insert(update.tiles.begin(), update.tiles.end());
  ASSERT_EQ(updated_map_.tiles.size(), survey_map_.tiles.size());
  std::size_t unchanged = 0;
  for (const auto& tile : updated_map_.tiles) {
    const map::TileEntry* before = survey_map_.findTile(tile.id);
    ASSERT_NE(before, nullptr) << map::tileStem(tile.id);
    EXPECT_NO_THROW(map::verifyTile(folder_ / "map", tile));
    if (changed.count(tile.id)) {
      EXPECT_EQ(tile.version, before->version + 1) << map::tileStem(tile.id);
      EXPECT_NE(tile.pcd_sha256, before->pcd_sha256) << map::tileStem(tile.id);
      continue;
    }
    ++unchanged;
    EXPECT_EQ(tile.version, before->version) << map::tileStem(tile.id);
    EXPECT_EQ(tile.pcd_sha256, before->pcd_sha256) << map::tileStem(tile.id);
    EXPECT_EQ(tile.bt_sha256, before->bt_sha256) << map::tileStem(tile.id);
    EXPECT_EQ(tile.search_sha256, before->search_sha256) << map::tileStem(tile.id);
  }
  EXPECT_GT(unchanged, changed.size());
}

TEST_F(service_FleetMapUpdate, TheBoatsSailTheNewVersionAndEveryScanIsStillVerified) {
  const std::string day2 = log("day2"), day3 = log("day3");
  EXPECT_NE(day3.find("(version 2,"), std::string::npos) << day3;
  const auto [answered2, ok2] = answeredAndOk(day2);
  const auto [answered3, ok3] = answeredAndOk(day3);
  EXPECT_GT(answered2, 60);
  EXPECT_EQ(ok2, answered2) << "on version 1";
  // How many uploads are answered depends on the replay's speed (rate 0): the per-boat throttle refused 0-13
  // of them in the runs measured (59-72 answered); what is answered must verify on either version.
  EXPECT_GT(answered3, 40);
  EXPECT_EQ(ok3, answered3) << "on version 2";
}

}  // namespace
}  // namespace rivermap
