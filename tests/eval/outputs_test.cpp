// The table, the JSON and the PNG of a report with known numbers.
#include <gtest/gtest.h>

#include <array>
#include <fstream>

#include "shared/eval/error_plot.hpp"
#include "shared/eval/report_json.hpp"
#include "shared/eval/report_table.hpp"
#include "tests/eval/synthetic_trajectory.hpp"

namespace rivermap::eval {
namespace {

using test::arcTrajectory;
using test::stampOf;

// 0.05 m east everywhere; 0.2 m up under the long cover (poses 500-699).
EvaluationReport knownReport(const Trajectory& gt) {
  const Trajectory est = test::perturbed(gt, [](int k, const Eigen::Isometry3d& pose) {
    Eigen::Isometry3d result = pose;
    result.translation() += Eigen::Vector3d(0.05, 0.0, k >= 500 && k < 700 ? 0.2 : 0.0);
    return result;
  });
  const std::vector<SectionLabel> labels = {{stampOf(0), CoverKind::kOpenSky, false},
                                            {stampOf(500), CoverKind::kLongCover, true},
                                            {stampOf(700), CoverKind::kOpenSky, false}};
  return evaluate(gt, est, labels);
}

class OutputsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::path(::testing::TempDir()) /
                 ("rivermap_eval_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::filesystem::path directory_;
  Trajectory gt_ = arcTrajectory();
};

std::string readBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t offset) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value = (value << 8) | static_cast<unsigned char>(bytes[offset + i]);
  return value;
}

TEST_F(OutputsTest, TableHasOneRowPerSectionWithTheNumbers) {
  const std::string table = formatReportTable(knownReport(gt_));
  EXPECT_NE(table.find("matched 1000 of 1000 estimated poses (0 unmatched"), std::string::npos) << table;
  for (const char* name : {"all", "open_sky", "short_cover", "long_cover", "monotonous_wall"})
    EXPECT_NE(table.find(std::string("\n") + name + " "), std::string::npos) << name << "\n" << table;
  EXPECT_NE(table.find("10m"), std::string::npos) << table;
  EXPECT_NE(table.find("100m"), std::string::npos) << table;
  // long_cover: ATE h 0.050 four times, ATE v rmse and max 0.200, 200 poses.
  const auto row = table.substr(table.find("\nlong_cover"));
  EXPECT_NE(row.find("0.050    0.050    0.050    0.050      0.200    0.200"), std::string::npos) << row;
  // short_cover has no poses: dashes, count 0.
  const auto empty_row = table.substr(table.find("\nshort_cover"), 100);
  EXPECT_NE(empty_row.find("-        -"), std::string::npos) << empty_row;
}

TEST_F(OutputsTest, JsonHasEveryNumberWithUnitsInTheKeys) {
  const auto path = directory_ / "report.json";
  writeReportJson(path, knownReport(gt_));
  const nlohmann::json json = nlohmann::json::parse(readBytes(path));
  EXPECT_EQ(json.at("alignment"), "none");
  EXPECT_EQ(json.at("estimate_pose_count"), 1000);
  EXPECT_EQ(json.at("matched_pose_count"), 1000);
  EXPECT_EQ(json.at("unmatched_pose_count"), 0);
  EXPECT_DOUBLE_EQ(json.at("max_gt_gap_s"), 0.25);
  const auto& sections = json.at("sections");
  for (const char* name : {"all", "open_sky", "short_cover", "long_cover", "monotonous_wall"})
    EXPECT_TRUE(sections.contains(name)) << name;
  const auto& all_h = sections.at("all").at("ate").at("horizontal");
  for (const char* key : {"rmse_m", "mean_m", "median_m", "max_m"}) EXPECT_NEAR(all_h.at(key), 0.05, 1e-9) << key;
  EXPECT_EQ(all_h.at("count"), 1000);
  EXPECT_NEAR(sections.at("long_cover").at("ate").at("vertical").at("max_m"), 0.2, 1e-9);
  EXPECT_NEAR(sections.at("open_sky").at("ate").at("vertical").at("max_m"), 0.0, 1e-9);
  EXPECT_TRUE(sections.at("long_cover").at("ate").contains("position_3d"));
  const auto& rpe = sections.at("all").at("rpe");
  ASSERT_EQ(rpe.size(), 2u);
  EXPECT_EQ(rpe[0].at("distance_m"), 10.0);
  EXPECT_EQ(rpe[1].at("distance_m"), 100.0);
  EXPECT_TRUE(rpe[0].at("rotation").contains("rmse_deg"));
  EXPECT_TRUE(rpe[0].at("translation_3d").contains("median_m"));
  EXPECT_TRUE(sections.at("short_cover").at("ate").at("horizontal").at("rmse_m").is_null());
  EXPECT_EQ(json.at("T_gt_est").at("translation_m").size(), 3u);
}

TEST_F(OutputsTest, PngHasTheSignatureAndTheRequestedSize) {
  GnssTimeline gnss;
  for (int k = 0; k < 100; ++k)
    gnss.push_back({stampOf(10 * k), k < 50 ? nmea::SolutionKind::kRtkFixed
                                     : k < 60 ? nmea::SolutionKind::kRtkFloat
                                     : k < 70 ? nmea::SolutionKind::kNone
                                              : nmea::SolutionKind::kSingle});
  const auto path = directory_ / "plot.png";
  writeErrorPlot(path, gt_, knownReport(gt_), gnss, {1200, 500});
  ASSERT_TRUE(std::filesystem::exists(path));
  const std::string bytes = readBytes(path);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(bigEndian32(bytes, 16), 1200u);
  EXPECT_EQ(bigEndian32(bytes, 20), 500u);
  // Written atomically: nothing but the PNG is left in the directory.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(directory_), std::filesystem::directory_iterator()),
            1);
}

TEST_F(OutputsTest, PngDefaultSizeWithoutGnss) {
  const auto path = directory_ / "plot.png";
  writeErrorPlot(path, gt_, knownReport(gt_), {});
  const std::string bytes = readBytes(path);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bigEndian32(bytes, 16), 1600u);
  EXPECT_EQ(bigEndian32(bytes, 20), 720u);
}

}  // namespace
}  // namespace rivermap::eval
