// The water level a map's band is cut at is checked against the pass's own sweeps (SurveyPass: the water plane
// below the LiDAR at the trajectory's height), so a manifest whose gauge value is wrong (rivermap-import writes
// 0 unless told) still gives the right band; map.json records the measured level, the gauge's and which was used.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "server/mapping/survey_pass.hpp"
#include "tests/support/starts_passes.hpp"

namespace rivermap::mapping {
namespace {

namespace fs = std::filesystem;

void setGauge(const fs::path& manifest, double water_level_m) {
  std::stringstream text;
  text << std::ifstream(manifest).rdbuf();
  const std::string replaced = std::regex_replace(text.str(), std::regex(R"("water_level_m": *[-0-9.e]+)"),
                                                  "\"water_level_m\": " + std::to_string(water_level_m));
  ASSERT_NE(replaced, text.str());
  std::ofstream(manifest) << replaced;
}

TEST(mapping_survey_water_level, MeasuredFromTheSweepsAndAWrongGaugeIsNotTaken) {
  const fs::path root = fs::temp_directory_path() / ("rivermap_survey_water_" + std::to_string(::getpid()));
  const dataset::PassDataset generated = test::generateScenarioPass(root, "tiny", "navigation", 12.0);
  const double truth_m = generated.manifest().water_level_m;  // 0.3 m: the simulator's gauge is exact
  const PassInput input{generated.folder(), kGroundTruthTrajectory};
  const SurveyPass right = SurveyPass::open(input, "vlp32c");
  ASSERT_TRUE(right.measuredWaterLevel());
  setGauge(generated.folder() / "manifest.json", truth_m + 0.5);
  const SurveyPass wrong = SurveyPass::open(input, "vlp32c");
  const map::PassProvenance provenance = wrong.provenance();
  std::printf("[ water ] tiny navigation, true trajectory: measured %.3f m from %zu sweeps (spread %.3f m), truth %.3f m\n",
              right.measuredWaterLevel()->level_m, right.measuredWaterLevel()->samples, right.measuredWaterLevel()->spread_m, truth_m);
  EXPECT_NEAR(right.measuredWaterLevel()->level_m, truth_m, 0.01);  // the easy world's flat water, true poses
  EXPECT_GE(right.measuredWaterLevel()->samples, 50u);
  EXPECT_DOUBLE_EQ(right.waterLevel_m(), truth_m);  // a gauge the measurement confirms is kept
  EXPECT_EQ(right.provenance().water_level_source, "gauge");
  EXPECT_DOUBLE_EQ(wrong.waterLevel_m(), right.measuredWaterLevel()->level_m);  // one it contradicts is not
  EXPECT_NEAR(wrong.gaugeWaterLevel_m(), truth_m + 0.5, 1e-9);
  EXPECT_EQ(provenance.water_level_source, "measured");
  ASSERT_TRUE(provenance.measured_water_level_m);
  EXPECT_DOUBLE_EQ(*provenance.measured_water_level_m, right.measuredWaterLevel()->level_m);
  EXPECT_DOUBLE_EQ(provenance.water_level_m, right.measuredWaterLevel()->level_m);
  EXPECT_NEAR(provenance.gauge_water_level_m, truth_m + 0.5, 1e-9);
  fs::remove_all(root);
}

}  // namespace
}  // namespace rivermap::mapping
