// The change evidence on the box river (box_river.hpp). A scanner 2 m above the water sails along the middle;
// its scans are cast against the boxes of each day's river, the map is cast against the first day's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "server/map_update/change_evidence.hpp"
#include "tests/map_update/box_river.hpp"

namespace rivermap::map_update {
namespace {

using namespace test;  // the box river

constexpr double kDay_s = 86400.0;
const double kFirstDay_s = 19599 * kDay_s;  // 2023-08-30

class map_update_ChangeEvidence : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<Box> built{kNorthWall, kSouthWall, kMooredBoat};
    for (double x = -50.0; x <= 50.0; x += 2.0) {
      const Eigen::Isometry3d T = poseAt(x);
      std::vector<Eigen::Vector3f> map_points;
      for (const auto& p : scanOf(built, T)) map_points.push_back((T * p.cast<double>()).cast<float>());
      evidence_.addMapPoints(map_points);
    }
  }
  /// One boat's pass along the river on `day`, one scan every 4 m, heading east or (odd boats) west.
  void sail(const std::vector<Box>& river, const std::string& boat, int day, int direction = 1) {
    for (int i = 0; i <= 20; ++i) {
      const double x = direction * (-40.0 + 4.0 * i);
      const Eigen::Isometry3d T = poseAt(x, direction > 0 ? 0.1 : M_PI - 0.1);
      const auto points = scanOf(river, T);
      const auto result = evidence_.observe({boat, kFirstDay_s + day * kDay_s + 3600.0 + 10.0 * i, T, &points});
      EXPECT_TRUE(result.used) << boat << " at x = " << x << ": " << result.reason;
    }
  }
  std::vector<MapChange> persistent() const {
    std::vector<MapChange> out;
    for (auto& c : evidence_.changes())
      if (c.persistent) out.push_back(c);
    return out;
  }
  ChangeEvidence evidence_;
};

const std::vector<Box> kAsBuilt{kNorthWall, kSouthWall, kMooredBoat};
const std::vector<Box> kChanged{kNorthWall, kSouthWall, kPontoon};  // the boat gone, the pontoon built

std::string describe(const std::vector<MapChange>& changes) {
  std::string out;
  for (const auto& c : changes) {
    char line[200];
    std::snprintf(line, sizeof line, "\n  %s %s, %zu voxels, (%.1f %.1f %.1f) - (%.1f %.1f %.1f), %zu boats, %zu days",
                  c.persistent ? "persistent" : "pending", toString(c.kind), c.voxels.size(), c.min_m.x(), c.min_m.y(),
                  c.min_m.z(), c.max_m.x(), c.max_m.y(), c.max_m.z(), c.provenance.boats.size(), c.provenance.days.size());
    out += line;
  }
  return out;
}

/// The change of `kind` whose voxels meet the box (grown by one voxel), or nullptr.
const MapChange* changeAt(const std::vector<MapChange>& changes, ChangeKind kind, const Box& box, double voxel_m) {
  for (const auto& c : changes)
    if (c.kind == kind && (c.min_m.array() <= box.max_m.array() + voxel_m).all() &&
        (c.max_m.array() >= box.min_m.array() - voxel_m).all())
      return &c;
  return nullptr;
}

void expectCovers(const MapChange& change, const Box& box, double voxel_m) {
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LE(change.min_m[axis], box.max_m[axis]) << "axis " << axis;
    EXPECT_GE(change.max_m[axis], box.min_m[axis]) << "axis " << axis;
    // Within two voxels of the box (what the scans see of it: its faces towards the river, not the wall side).
    EXPECT_GE(change.min_m[axis], box.min_m[axis] - 2.0 * voxel_m) << "axis " << axis;
    EXPECT_LE(change.max_m[axis], box.max_m[axis] + 2.0 * voxel_m) << "axis " << axis;
  }
}

TEST_F(map_update_ChangeEvidence, AnUnchangedRiverShowsNoChange) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kAsBuilt, boat, day, boat[5] == '2' ? -1 : 1);
  const auto changes = evidence_.changes();
  EXPECT_TRUE(changes.empty()) << describe(changes);
}

TEST_F(map_update_ChangeEvidence, ThreeBoatsOnTwoDaysMakeBothChangesPersistent) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day, boat[5] == '2' ? -1 : 1);
  // The pontoon, the boat, and the wall the boat hid: the map never had it, so it is new to the map too.
  const auto changes = persistent();
  const double voxel_m = evidence_.config().voxel_m;
  ASSERT_EQ(changes.size(), 3u) << describe(evidence_.changes());
  const MapChange* added = changeAt(changes, ChangeKind::kAdded, kPontoon, voxel_m);
  const MapChange* removed = changeAt(changes, ChangeKind::kRemoved, kMooredBoat, voxel_m);
  const MapChange* revealed = changeAt(changes, ChangeKind::kAdded, kWallBehindTheBoat, voxel_m);
  ASSERT_TRUE(added && removed && revealed) << describe(changes);
  expectCovers(*added, kPontoon, voxel_m);
  expectCovers(*removed, kMooredBoat, voxel_m);
  expectCovers(*revealed, kWallBehindTheBoat, voxel_m);
  for (const auto* change : {added, removed, revealed}) {
    EXPECT_EQ(change->provenance.boats, (std::vector<std::string>{"boat-1", "boat-2", "boat-3"}));
    EXPECT_EQ(change->provenance.days, (std::vector<std::int64_t>{19599, 19600}));
    EXPECT_GE(change->provenance.first_seen_s, kFirstDay_s);
    EXPECT_LT(change->provenance.last_seen_s, kFirstDay_s + 2 * kDay_s);
  }
  // The pontoon's points are its returns: on its faces, none on the walls.
  EXPECT_GT(added->points_m.size(), 100u);
  for (const auto& p : added->points_m) {
    EXPECT_GE(p.x(), kPontoon.min_m.x() - 1e-3);
    EXPECT_LE(p.x(), kPontoon.max_m.x() + 1e-3);
    EXPECT_LE(p.y(), kPontoon.max_m.y() + 1e-3);
  }
}

TEST_F(map_update_ChangeEvidence, WithTheSurveysFreeSpaceTheWallTheBoatHidIsUnmappedNotNew) {
  // The survey saw the river free up to the walls' faces, except behind the moored boat (its shadow).
  evidence_.setSeenFree([](const Eigen::Vector3d& p) {
    const bool behind_the_boat = p.x() > kMooredBoat.min_m.x() && p.x() < kMooredBoat.max_m.x() && p.y() > kMooredBoat.min_m.y();
    return p.y() > -10.0 && p.y() < 10.0 && !behind_the_boat;
  });
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day, boat[5] == '2' ? -1 : 1);
  const auto changes = persistent();
  const double voxel_m = evidence_.config().voxel_m;
  ASSERT_EQ(changes.size(), 2u) << describe(evidence_.changes());
  EXPECT_TRUE(changeAt(changes, ChangeKind::kAdded, kPontoon, voxel_m)) << describe(changes);
  EXPECT_TRUE(changeAt(changes, ChangeKind::kRemoved, kMooredBoat, voxel_m)) << describe(changes);
}

TEST_F(map_update_ChangeEvidence, OneBoatOncePendsAndChangesNothing) {
  sail(kChanged, "boat-1", 0);
  const auto changes = evidence_.changes();
  EXPECT_TRUE(persistent().empty());
  ASSERT_EQ(changes.size(), 3u) << "the pontoon, the boat and the wall behind it listed as pending" << describe(changes);
  for (const auto& c : changes) EXPECT_EQ(c.provenance.boats, std::vector<std::string>{"boat-1"});
}

TEST_F(map_update_ChangeEvidence, OneBoatOnTwoDaysOrThreeBoatsOnOneDayPend) {
  for (int day = 0; day < 2; ++day) sail(kChanged, "boat-1", day);
  EXPECT_TRUE(persistent().empty()) << "one boat";
  for (const char* boat : {"boat-2", "boat-3"}) sail(kChanged, boat, 5);
  EXPECT_EQ(persistent().size(), 3u) << "three boats on days 0, 1 and 5" << describe(evidence_.changes());
}

TEST_F(map_update_ChangeEvidence, AVesselMooredForADayIsDroppedWhenItLeaves) {
  const std::vector<Box> visitor{kNorthWall, kSouthWall, kMooredBoat, kPontoon};  // the pontoon stands in for a visitor
  for (const char* boat : {"boat-1", "boat-2", "boat-3", "boat-4"}) sail(visitor, boat, 0);
  EXPECT_TRUE(persistent().empty()) << "one day, however many boats";
  EXPECT_EQ(evidence_.changes().size(), 1u) << "pending" << describe(evidence_.changes());
  for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kAsBuilt, boat, 1);
  // Gone on the next day: what those scans saw of it is dropped, at most an edge they did not see stays pending.
  for (const auto& change : evidence_.changes()) {
    EXPECT_FALSE(change.persistent) << describe(evidence_.changes());
    EXPECT_LE(change.voxels.size(), 8u) << describe(evidence_.changes());
  }
  sail(kAsBuilt, "boat-1", 1 + evidence_.config().pending_expiry_days);
  EXPECT_TRUE(evidence_.changes().empty()) << "forgotten a week later" << describe(evidence_.changes());
}

TEST_F(map_update_ChangeEvidence, TheWaterAtAnyTideIsNoChange) {
  // The map has no water (the builder leaves it out); the scans see it everywhere, at two tides.
  for (int day = 0; day < 2; ++day) {
    const Box water{{-60, -10, -1}, {60, 10, day == 0 ? 0.0 : 0.4}};
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail({kNorthWall, kSouthWall, kMooredBoat, water}, boat, day);
  }
  EXPECT_TRUE(evidence_.changes().empty()) << describe(evidence_.changes());
}

TEST_F(map_update_ChangeEvidence, AMisplacedScanIsNotUsed) {
  const Eigen::Isometry3d truth = poseAt(0.0);
  const auto points = scanOf(kAsBuilt, truth);
  Eigen::Isometry3d wrong = truth;
  wrong.translation().y() += 4.0;
  wrong.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const auto result = evidence_.observe({"boat-1", kFirstDay_s, wrong, &points});
  EXPECT_FALSE(result.used);
  EXPECT_NE(result.reason.find("placed wrongly"), std::string::npos) << result.reason;
  EXPECT_EQ(evidence_.trackedVoxels(), 0u);
  const std::vector<Eigen::Vector3f> none;
  EXPECT_FALSE(evidence_.observe({"boat-1", kFirstDay_s, truth, &none}).used);
  const std::vector<Eigen::Vector3f> nan{Eigen::Vector3f::Constant(NAN)};
  EXPECT_FALSE(evidence_.observe({"boat-1", kFirstDay_s, truth, &nan}).used);
}

TEST_F(map_update_ChangeEvidence, AnAppliedChangeIsTheMapAfterwards) {
  for (int day = 0; day < 2; ++day)
    for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, day);
  for (const auto& change : persistent()) evidence_.applied(change);
  EXPECT_TRUE(evidence_.changes().empty()) << "the evidence was spent";
  for (const char* boat : {"boat-1", "boat-2", "boat-3"}) sail(kChanged, boat, 2);
  EXPECT_TRUE(evidence_.changes().empty()) << "the changed river is the map now";
}

TEST(map_update_VoxelRay, VisitsEveryVoxelBeforeTheEndOnce) {
  std::vector<Eigen::Vector3i> visited;
  forEachVoxelBefore({0.25, 0.25, 0.25}, {2.25, 0.25, 0.25}, 0.5, [&](const Eigen::Vector3i& v) { visited.push_back(v); });
  ASSERT_EQ(visited.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(visited[static_cast<std::size_t>(i)], Eigen::Vector3i(i, 0, 0));
  visited.clear();
  forEachVoxelBefore({0.1, 0.2, 0.3}, {-1.9, 1.3, 2.2}, 0.5, [&](const Eigen::Vector3i& v) { visited.push_back(v); });
  ASSERT_EQ(visited.size(), 4u + 2u + 4u) << "one voxel per face crossed";
  for (std::size_t i = 1; i < visited.size(); ++i) EXPECT_EQ((visited[i] - visited[i - 1]).cwiseAbs().sum(), 1);
  EXPECT_EQ(visited.front(), Eigen::Vector3i(0, 0, 0));
  EXPECT_NE(visited.back(), Eigen::Vector3i(-4, 2, 4));
  EXPECT_EQ((visited.back() - Eigen::Vector3i(-4, 2, 4)).cwiseAbs().sum(), 1);
}

TEST(map_update_VoxelKey, PacksNegativeAndLargeIndices) {
  for (const Eigen::Vector3i& v : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(-1, 5, -7), Eigen::Vector3i(1000000, -1000000, 3)})
    EXPECT_EQ(unpackVoxel(packVoxel(v)), v);
  Eigen::Vector3i out;
  EXPECT_FALSE(voxelOf({NAN, 0, 0}, 0.5, out));
  EXPECT_FALSE(voxelOf({1e9, 0, 0}, 0.5, out));
}

}  // namespace
}  // namespace rivermap::map_update
