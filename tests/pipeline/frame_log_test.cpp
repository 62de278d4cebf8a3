// The per-sweep log read back for the least squares (rivermap-odometry --from-odometry --log): the sigmas and
// which sweeps the match placed come back as written, and a log that is not the run's is refused by name.
#include "client/pipeline/frame_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "shared/core/input_error.hpp"

namespace rivermap::pipeline {
namespace {

namespace fs = std::filesystem;

/// Three sweeps: matched by the scans (a bare bank: x unseen), seeded by a FIX, matched again from FLOAT.
PassOdometryResult threeSweeps() {
  PassOdometryResult result;
  for (int i = 0; i < 3; ++i) {
    FrameLog f;
    f.stamp_s = 100.0 + 0.1 * i;
    f.estimate.matched = true;
    Eigen::Matrix<double, 6, 1> information;
    information << 0.0, 1.0 / (0.002 * 0.002), 1.0 / (0.004 * 0.004), 1e8, 1e8, 1.0 / (4e-5 * 4e-5);
    f.estimate.icp.information = information.asDiagonal();
    result.frames.push_back(f);
    result.odom.push_back({f.stamp_s, Eigen::Isometry3d::Identity()});
  }
  result.frames[0].estimate.icp.degeneracy.axis_degenerate[0] = true;  // held at the guess along the bank
  result.frames[0].estimate.guess_sigma_m = 0.03;
  result.frames[1].seeded_by_gnss = true;
  result.frames[2].float_guarded = true;
  return result;
}

class pipeline_frame_log : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("rivermap_frame_log_" + std::to_string(::getpid()));
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }
  std::string readBack(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(pipeline_frame_log, SigmasAndWhatTheMatchPlacedComeBackAsWritten) {
  const PassOdometryResult result = threeSweeps();
  const fs::path path = dir / "odometry.tum.csv";
  writeFrameLog(path, result);
  const auto odometry = asOdometry(result.odom);
  const auto read = readMatchSigmas(path, odometry);
  const auto direct = matchSigmas(result);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_TRUE(read[0].usable);
  EXPECT_FALSE(read[1].usable);  // pulled towards its FIX: not the match's pose
  EXPECT_FALSE(read[2].usable);  // matched again from FLOAT
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].usable, direct[i].usable) << i;
    for (std::size_t a = 0; a < 6; ++a) EXPECT_NEAR(read[i].sigma[a], direct[i].sigma[a], 1e-3 * direct[i].sigma[a]) << i << " " << a;
  }
  EXPECT_NEAR(read[0].sigma[1], 0.002, 1e-6);
  EXPECT_NEAR(read[0].sigma[5], 4e-5, 1e-8);
  EXPECT_NEAR(read[0].sigma[0], 0.03, 1e-9);  // the bare bank's direction: held at the guess, known to its sigma
  EXPECT_GE(read[1].sigma[0], positioning::kUnseenSigma);  // not held there: the match saw nothing along x
}

TEST_F(pipeline_frame_log, ALogOfAnotherRunIsRefusedByFileAndLine) {
  const PassOdometryResult result = threeSweeps();
  const fs::path path = dir / "odometry.tum.csv";
  writeFrameLog(path, result);
  auto odometry = asOdometry(result.odom);
  odometry[1].stamp_s += 0.05;
  try {
    readMatchSigmas(path, odometry);
    FAIL() << "another run's stamps were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ":3: field stamp_s"), std::string::npos) << e.what();
  }
  odometry = asOdometry(result.odom);
  odometry.push_back({100.3, Eigen::Isometry3d::Identity()});
  EXPECT_THROW(readMatchSigmas(path, odometry), InputError);  // fewer rows than frames
}

TEST_F(pipeline_frame_log, AnOldLogWithoutSigmasOrAMangledRowIsRefused) {
  const fs::path old_log = dir / "old.csv";
  std::ofstream(old_log) << "stamp_s,mode,points,sampled,correspondences,inliers,inlier_ratio,rmse_m,scale_m,iterations,"
                            "degenerate_x,degenerate_y,degenerate_z,degenerate_roll,degenerate_pitch,degenerate_yaw,"
                            "preprocess_ms,register_ms,map_ms\n100.0,odometry,1,1,1,1,1,0.01,0.01,1,0,0,0,0,0,0,1,1,1\n";
  const auto odometry = asOdometry(threeSweeps().odom);
  EXPECT_THROW(readMatchSigmas(old_log, odometry), InputError);

  const fs::path path = dir / "mangled.csv";
  writeFrameLog(path, threeSweeps());
  std::string text = readBack(path);
  const std::size_t last_comma = text.rfind(',');
  const std::size_t yaw_comma = text.rfind(',', last_comma - 1);  // sigma_yaw_rad sits before guess_sigma_m
  text.replace(yaw_comma + 1, last_comma - yaw_comma - 1, "nan");
  std::ofstream(path) << text;
  try {
    readMatchSigmas(path, odometry);
    FAIL() << "a NaN sigma was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_yaw_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rivermap::pipeline
