// The server's change monitor on the box river: tiles read through the loader once each, scans voted on its
// thread, the list written as JSON with the boats and days that saw each change, a full queue dropping scans.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "server/map_update/change_list_json.hpp"
#include "server/map_update/change_monitor.hpp"
#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "tests/map_update/box_river.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::map_update {
namespace {

using namespace test;  // the box river

constexpr double kTileSize_m = 50.0;
constexpr double kDay_s = 86400.0;
const double kFirstDay_s = 19599 * kDay_s;  // 2023-08-30

/// The as-built river's points, by 50 m tile, as a map folder would hand them out.
std::map<map::TileId, std::vector<Eigen::Vector3f>> builtTiles() {
  std::map<map::TileId, std::vector<Eigen::Vector3f>> tiles;
  for (double x = -50.0; x <= 50.0; x += 2.0) {
    const Eigen::Isometry3d T = poseAt(x);
    for (const auto& p : scanOf({kNorthWall, kSouthWall, kMooredBoat}, T)) {
      const Eigen::Vector3f p_map = (T * p.cast<double>()).cast<float>();
      tiles[map::tileOf(p_map.x(), p_map.y(), kTileSize_m)].push_back(p_map);
    }
  }
  return tiles;
}

class map_update_ChangeMonitor : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::path(::testing::TempDir()) / ("change_monitor_" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    tiles_ = builtTiles();
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  /// The tiles without OctoMap trees: additions are judged by the points alone.
  TileFilesLoader loader() {
    return [this](map::TileId id) {
      ++reads_[id];
      const auto found = tiles_.find(id);
      return found == tiles_.end() ? MapTileFiles{} : MapTileFiles{found->second, {}};
    };
  }
  static ChangeMonitorConfig withoutTrees() {
    ChangeMonitorConfig config;
    config.judge_additions_by_free_space = false;
    return config;
  }
  /// Offers one boat's pass on `day`; the number of offers taken.
  std::size_t sail(ChangeMonitor& monitor, const std::string& boat, int day) {
    std::size_t taken = 0;
    for (int i = 0; i <= 20; ++i) {
      const Eigen::Isometry3d T = poseAt(-40.0 + 4.0 * i, 0.1);
      std::vector<Eigen::Vector3d> points;
      for (const auto& p : scanOf({kNorthWall, kSouthWall, kPontoon}, T)) points.push_back(p.cast<double>());
      taken += monitor.offer(boat, kFirstDay_s + day * kDay_s + 10.0 * i, T, points);
    }
    return taken;
  }
  std::filesystem::path folder_;
  std::map<map::TileId, std::vector<Eigen::Vector3f>> tiles_;
  std::map<map::TileId, int> reads_;
};

TEST_F(map_update_ChangeMonitor, WritesTheChangesWithTheirBoatsAndDays) {
  ChangeMonitorConfig config = withoutTrees();
  config.changes_file = folder_ / "map_changes.json";
  config.queue_capacity = 1000;
  {
    ChangeMonitor monitor(config, kTileSize_m, 7, loader());
    for (int day = 0; day < 2; ++day)
      for (const char* boat : {"boat-1", "boat-2", "boat-3"}) EXPECT_EQ(sail(monitor, boat, day), 21u);
    monitor.drain();
    const auto stats = monitor.stats();
    EXPECT_EQ(stats.offered, 126u);
    EXPECT_EQ(stats.used, 126u);
    EXPECT_EQ(stats.dropped, 0u);
    std::size_t persistent = 0;
    for (const auto& c : monitor.changes()) persistent += c.persistent;
    EXPECT_EQ(persistent, 3u) << "the pontoon, the boat gone and the wall it hid";
  }  // stopping writes the list
  for (const auto& [tile, reads] : reads_) EXPECT_EQ(reads, 1) << "tile " << tile.ix << " " << tile.iy << " read once";
  EXPECT_EQ(reads_.count({0, 0}), 1u);
  const auto list = nlohmann::json::parse(io::readFile(config.changes_file));
  EXPECT_EQ(list.at("map_version"), 7);
  EXPECT_EQ(list.at("scans").at("used"), 126);
  EXPECT_EQ(list.at("tiles_read"), tiles_.size());
  std::size_t persistent = 0;
  for (const auto& change : list.at("changes")) {
    if (change.at("state") != "persistent") continue;
    ++persistent;
    EXPECT_EQ(change.at("boats"), nlohmann::json({"boat-1", "boat-2", "boat-3"}));
    EXPECT_EQ(change.at("days"), nlohmann::json({"2023-08-30", "2023-08-31"}));
    EXPECT_EQ(change.at("first_seen_utc").get<std::string>().substr(0, 10), "2023-08-30");
    EXPECT_GT(change.at("voxel_votes_changed").get<int>(), change.at("voxel_votes_same").get<int>());
    if (change.at("kind") == "removed") {
      EXPECT_EQ(change.at("tiles"), nlohmann::json::array({{0, 0}})) << change.dump();
    } else if (change.at("min_m")[0].get<double>() < 0.0) {
      EXPECT_EQ(change.at("tiles"), nlohmann::json::array({{-1, -1}})) << "the pontoon: " << change.dump();
    }
  }
  EXPECT_EQ(persistent, 3u);
}

TEST_F(map_update_ChangeMonitor, AFullQueueDropsScansAndCountsThem) {
  ChangeMonitorConfig config = withoutTrees();
  config.queue_capacity = 1;
  ChangeMonitor monitor(config, kTileSize_m, 1, loader());
  const std::size_t taken = sail(monitor, "boat-1", 0) + sail(monitor, "boat-2", 0);
  monitor.drain();
  const auto stats = monitor.stats();
  EXPECT_EQ(stats.offered, 42u);
  EXPECT_LT(taken, 42u) << "a scan takes milliseconds to vote: 42 offered at once cannot all fit one place";
  EXPECT_EQ(stats.dropped, 42u - taken);
  EXPECT_EQ(stats.used + stats.ignored, taken);
}

TEST_F(map_update_ChangeMonitor, ATileThatFailsToLoadLeavesTheRest) {
  ChangeMonitorConfig config = withoutTrees();
  ChangeMonitor monitor(config, kTileSize_m, 1, [this](map::TileId id) {
    if (id == map::TileId{-1, -1}) throw std::runtime_error("tiles/tile_-1_-1.pcd: checksum mismatch");
    return loader()(id);
  });
  sail(monitor, "boat-1", 0);
  monitor.drain();
  EXPECT_GT(monitor.stats().used + monitor.stats().ignored, 0u);
  EXPECT_EQ(monitor.stats().tiles_read, tiles_.size() - 1);
}

TEST_F(map_update_ChangeMonitor, ResumesTheEvidenceOfAnEarlierRunOfTheSameMap) {
  ChangeMonitorConfig config = withoutTrees();
  config.changes_file = folder_ / "map_changes.json";
  config.queue_capacity = 1000;
  {  // day 0: three boats, then the server stops
    ChangeMonitor monitor(config, kTileSize_m, 7, loader());
    EXPECT_FALSE(monitor.stats().resumed);
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(monitor, boat, 0);
  }
  ASSERT_TRUE(std::filesystem::exists(evidenceFileOf(config.changes_file)));
  std::size_t persistent = 0;
  {  // day 1 on a restarted server: both days count
    ChangeMonitor monitor(config, kTileSize_m, 7, loader());
    EXPECT_TRUE(monitor.stats().resumed);
    EXPECT_GT(monitor.stats().tracked_voxels, 100u);
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(monitor, boat, 1);
    monitor.drain();
    for (const auto& c : monitor.changes()) persistent += c.persistent;
  }
  EXPECT_EQ(persistent, 3u);
  {  // a rebuilt map (version 8): the old evidence is not its evidence
    ChangeMonitor monitor(config, kTileSize_m, 8, loader());
    EXPECT_FALSE(monitor.stats().resumed);
    EXPECT_TRUE(monitor.changes().empty());
  }
}

// Two servers on one change list would overwrite each other's evidence: the second one is refused.
TEST_F(map_update_ChangeMonitor, TwoMonitorsCannotShareOneList) {
  ChangeMonitorConfig config = withoutTrees();
  config.changes_file = folder_ / "map_changes.json";
  const ChangeMonitor first(config, kTileSize_m, 7, loader());
  const std::string error = rivermap::test::errorOf([&] { ChangeMonitor second(config, kTileSize_m, 7, loader()); });
  EXPECT_NE(error.find("the map change list " + config.changes_file.string() + " is in use by pid"), std::string::npos) << error;
}

TEST_F(map_update_ChangeMonitor, ADamagedEvidenceFileIsRefusedNamingTheFileAndField) {
  ChangeMonitorConfig config = withoutTrees();
  config.changes_file = folder_ / "map_changes.json";
  {
    ChangeMonitor monitor(config, kTileSize_m, 7, loader());
    sail(monitor, "boat-1", 0);
  }
  const auto file = evidenceFileOf(config.changes_file);
  const std::string whole = io::readFile(file);
  const auto refused = [&](const std::string& bytes, const std::string& field) {
    io::writeFileAtomically(file, bytes);
    try {
      ChangeMonitor monitor(config, kTileSize_m, 7, loader());
      ADD_FAILURE() << "accepted an evidence file damaged at " << field;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(file.string()), std::string::npos) << error.what();
      EXPECT_NE(std::string(error.what()).find("field " + field), std::string::npos) << error.what();
    }
  };
  refused(whole.substr(0, whole.size() / 2), "");  // cut short: whichever field it ends in
  refused("not an evidence file at all", "magic");
  std::string other_voxel = whole;
  other_voxel[8 + 24 + 4 + 4 + 8] ^= 0x40;  // a byte of voxel_m (after the magic's count and text, version, mark, map version)
  refused(other_voxel, "voxel_m");
}

TEST(map_update_ChangeListJson, UtcDatesAndTimes) {
  EXPECT_EQ(utcDate(0), "1970-01-01");
  EXPECT_EQ(utcDate(19599), "2023-08-30");
  EXPECT_EQ(utcTime(19599 * 86400.0 + 3723.25), "2023-08-30T01:02:03.250Z");
  EXPECT_EQ(utcTime(59.9996), "1970-01-01T00:00:59.999Z");
}

}  // namespace
}  // namespace rivermap::map_update
