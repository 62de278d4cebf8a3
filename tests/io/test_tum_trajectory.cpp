#include "shared/io/tum_trajectory.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "shared/core/input_error.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::io {
namespace {

using test::errorOf;

using TumTest = test::TempDirTest;



TEST_F(TumTest, RoundTripKeepsMicrosecondsAndTenthsOfMillimetres) {
  Trajectory trajectory;
  for (int i = 0; i < 50; ++i) {
    StampedPose pose;
    pose.stamp_s = 1'700'000'000.123456 + 0.1 * i;
    pose.T_map_frame.translate(Eigen::Vector3d(1000.12345 + i, -2.5 * i, 0.01 * i));
    pose.T_map_frame.rotate(Eigen::AngleAxisd(0.07 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    trajectory.push_back(pose);
  }
  writeTum(path("traj.tum"), trajectory);
  const Trajectory read = readTum(path("traj.tum"));
  ASSERT_EQ(read.size(), trajectory.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_NEAR(read[i].stamp_s, trajectory[i].stamp_s, 1e-6);
    EXPECT_LT((read[i].T_map_frame.translation() - trajectory[i].T_map_frame.translation()).norm(), 1e-4);
    EXPECT_LT((read[i].T_map_frame.linear() - trajectory[i].T_map_frame.linear()).norm(), 1e-8);
  }
}

TEST_F(TumTest, EmptyTrajectoryRoundTrips) {
  writeTum(path("empty.tum"), {});
  EXPECT_TRUE(readTum(path("empty.tum")).empty());
}

TEST_F(TumTest, CommentsBlankLinesTabsAndCrlfAreAccepted) {
  const auto file = writeText("t.tum", "# header\r\n\r\n1.0\t1 2 3  0 0 0 1\r\n  # indented comment\n2.0 4 5 6 0 0 1 0\n");
  const Trajectory read = readTum(file);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[1].T_map_frame.translation(), Eigen::Vector3d(4, 5, 6));
  EXPECT_NEAR(read[1].T_map_frame.linear()(0, 0), -1.0, 1e-12);  // 180 degrees about z
}

TEST_F(TumTest, MalformedLinesNameFileLineAndField) {
  const auto error = [&](const std::string& content) {
    const auto file = writeText("bad.tum", content);
    return errorOf([&] { readTum(file); });
  };
  const std::string name = path("bad.tum").string();
  EXPECT_CONTAINS(error("1 2 3\n"), name + ":1: expected 8 fields");
  EXPECT_CONTAINS(error("0 0 0 0 0 0 0 1\n1 0 0 zero 0 0 0 1\n"), name + ":2: field z: 'zero'");
  EXPECT_CONTAINS(error("1 0 0 0 0 0 0 1\n1 nan 0 0 0 0 0 1\n"), ":2: field x");
  EXPECT_CONTAINS(error("1 0 0 0 0 0 0 2\n"), ":1: field q");
  EXPECT_CONTAINS(error("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"), ":2: field t");
  EXPECT_CONTAINS(errorOf([&] { readTum(path("absent.tum")); }), "absent.tum");
}

}  // namespace
}  // namespace rivermap::io
