// The map changes the server saw in the product-chain fleet run (service_fleet_three_boats_tiny_product_chain,
// rivermap-fleet --map-changes): two boats sail tiny's navigation pass (2023-08-30: a 0.3 m higher tide, 30 %
// of the moored boats moved along the bank, 20 % gone), the third the survey the map was built from
// (2023-05-12). Judged against the simulator's world (world.json: which boxes exist in which pass).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <regex>

#include "shared/io/atomic_file.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap {
namespace {

namespace fs = std::filesystem;

struct Box2 {
  Eigen::Vector3d min_m, max_m;
};

/// The map-axes box around a world box, grown by margin_m.
Box2 boundsOf(const sim::Box& box, double margin_m) {
  Box2 out{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    const Eigen::Vector3d p = box.center_m + R * box.half_extents_m.cwiseProduct(sign);
    out.min_m = out.min_m.cwiseMin(p);
    out.max_m = out.max_m.cwiseMax(p);
  }
  out.min_m.array() -= margin_m;
  out.max_m.array() += margin_m;
  return out;
}

bool meets(const nlohmann::json& change, const Box2& box) {
  for (int axis = 0; axis < 3; ++axis)
    if (change.at("min_m")[axis].get<double>() > box.max_m[axis] || change.at("max_m")[axis].get<double>() < box.min_m[axis])
      return false;
  return true;
}

class service_FleetMapChanges : public ::testing::Test {
 protected:
  // What cannot be read fails every test (a failure in SetUpTestSuite would only skip them).
  static void SetUpTestSuite() {
    try {
      const char* build = std::getenv("RIVERMAP_BUILD_DIR");
      if (!build) throw std::runtime_error("RIVERMAP_BUILD_DIR not set (ctest sets it)");
      build_ = build;
      list_ = nlohmann::json::parse(io::readFile(build_ / "tests/service/fleet_chain/map_changes.json"));
      std::vector<std::string> passes;
      world_ = sim::readWorldJson(build_ / "tests/odometry/regression_tiny/world.json", &passes);
      if (passes != std::vector<std::string>{"survey", "navigation"}) throw std::runtime_error("world.json: not tiny's two passes");
    } catch (const std::exception& error) {
      load_error_ = error.what();
    }
  }
  void SetUp() override { ASSERT_TRUE(load_error_.empty()) << load_error_; }
  /// The moored boats that are in one pass and not the other (gone, moved away, moved there).
  static std::vector<Box2> changedMooredBoats(double margin_m) {
    std::vector<Box2> out;
    for (const auto& box : world_.boxes)
      if (box.surface == sim::SurfaceClass::kMooredBoat && (box.passes & 3u) != 3u) out.push_back(boundsOf(box, margin_m));
    return out;
  }
  static nlohmann::json list_;
  static sim::World world_;
  static std::string load_error_;
  static fs::path build_;
};

nlohmann::json service_FleetMapChanges::list_;
sim::World service_FleetMapChanges::world_;
std::string service_FleetMapChanges::load_error_;
fs::path service_FleetMapChanges::build_;

TEST_F(service_FleetMapChanges, EveryVerifiedScanVotedAndNoneWasDropped) {
  // "stopped: N answered (K ok)": each ok answer offered its scan.
  const std::string log = io::readFile(build_ / "tests/service/fleet_chain/server.log");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(stopped: \d+ answered \((\d+) ok\))"))) << log;
  const int ok = std::stoi(m[1]);
  const auto& scans = list_.at("scans");
  EXPECT_GT(ok, 30);
  EXPECT_EQ(scans.at("offered").get<int>(), ok);
  EXPECT_EQ(scans.at("used").get<int>(), ok) << scans.dump();
  EXPECT_EQ(scans.at("dropped").get<int>(), 0);
}

TEST_F(service_FleetMapChanges, NothingIsPersistentAfterOneDayOfChange) {
  for (const auto& change : list_.at("changes")) EXPECT_EQ(change.at("state"), "pending") << change.dump();
}

// Measured 2026-12-21 over three runs: three changes of 16-58 voxels, each at a moored boat that came or went
// (one arrived, two gone; 6 came or went in all), and one to three of 4-7 voxels on walls and at a moored boat
// that stayed.
TEST_F(service_FleetMapChanges, TheLargeChangesAreMooredBoatsThatCameOrWent) {
  const auto moved = changedMooredBoats(1.0);
  ASSERT_FALSE(moved.empty());
  std::size_t large = 0, small = 0;
  for (const auto& change : list_.at("changes")) {
    if (change.at("voxels").get<int>() < 10) {
      ++small;
      continue;
    }
    ++large;
    bool found = false;
    for (const auto& box : moved) found = found || meets(change, box);
    EXPECT_TRUE(found) << "a change of 10 or more voxels where no moored boat came or went: " << change.dump();
  }
  EXPECT_GE(large, 2u);
  EXPECT_LE(small, 8u);
  std::printf("pending changes: %zu of 10 or more voxels (%zu moored boats came or went), %zu smaller\n", large, moved.size(), small);
}

}  // namespace
}  // namespace rivermap
