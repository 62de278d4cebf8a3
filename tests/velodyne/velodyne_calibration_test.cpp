// Calibration files in the ROS velodyne_pointcloud YAML: the real ones read as their numbers say, the manuals'
// nominal tables agree with them, and every broken file fails with the file and the laser named.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "shared/velodyne/velodyne_calibration.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::velodyne {
namespace {

const std::string kParams = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/params/";
constexpr double kDeg = M_PI / 180.0;

TEST(velodyne_VelodyneCalibration, RealVlp16File) {
  const auto calibration = readVelodyneCalibration(kParams + "VLP16db.yaml", VelodyneModel::kVlp16);
  ASSERT_EQ(calibration.lasers.size(), 16u);
  EXPECT_DOUBLE_EQ(calibration.distance_resolution_m, 0.002);
  EXPECT_NEAR(calibration.lasers[0].vert_correction_rad, -15 * kDeg, 1e-12);
  EXPECT_NEAR(calibration.lasers[15].vert_correction_rad, 15 * kDeg, 1e-12);
  EXPECT_EQ(calibration.lasers[0].ring, 0);
  EXPECT_EQ(calibration.lasers[1].ring, 8);  // +1 deg
  EXPECT_EQ(calibration.lasers[15].ring, 15);
  EXPECT_FALSE(calibration.lasers[3].two_pt_correction_available);
}

// The manuals' tables in nominalCalibration() against the files VeloView and ROS ship.
TEST(velodyne_VelodyneCalibration, NominalTablesMatchTheShippedFiles) {
  const struct {
    const char* file;
    VelodyneModel model;
  } cases[] = {{"VLP16db.yaml", VelodyneModel::kVlp16}, {"VeloView-VLP-32C.yaml", VelodyneModel::kVlp32c}};
  for (const auto& c : cases) {
    const auto file = readVelodyneCalibration(kParams + c.file, c.model);
    const auto nominal = nominalCalibration(c.model);
    EXPECT_DOUBLE_EQ(file.distance_resolution_m, nominal.distance_resolution_m) << c.file;
    for (size_t i = 0; i < file.lasers.size(); ++i) {
      EXPECT_NEAR(file.lasers[i].vert_correction_rad, nominal.lasers[i].vert_correction_rad, 1e-3 * kDeg) << c.file << " laser " << i;
      EXPECT_NEAR(file.lasers[i].rot_correction_rad, nominal.lasers[i].rot_correction_rad, 1e-3 * kDeg) << c.file << " laser " << i;
      EXPECT_EQ(file.lasers[i].ring, nominal.lasers[i].ring) << c.file << " laser " << i;
    }
  }
}

std::string laser(int id, const std::string& extra = "") {
  return "- {laser_id: " + std::to_string(id) + ", rot_correction: 0.0, vert_correction: " + std::to_string(0.01 * id) +
         ", dist_correction: 0.0" + extra + "}\n";
}

std::string lasers(int count, int skip = -1, int repeat = -1) {
  std::string text = "lasers:\n";
  for (int id = 0; id < count; ++id) {
    if (id == skip) continue;
    text += laser(id);
    if (id == repeat) text += laser(id);
  }
  return text;
}

class velodyne_VelodyneCalibrationErrors : public test::TempDirTest {};

TEST_F(velodyne_VelodyneCalibrationErrors, BrokenFilesNameTheFileAndTheLaser) {
  const auto read = [&](const std::string& name, const std::string& text) {
    const auto file = writeText(name, text);
    return test::errorOf([&] { readVelodyneCalibration(file, VelodyneModel::kVlp16); });
  };
  auto error = read("missing.yaml", lasers(16, 5));
  EXPECT_CONTAINS(error, "missing.yaml");
  EXPECT_CONTAINS(error, "laser_id 5 is missing");
  EXPECT_CONTAINS(read("twice.yaml", lasers(16, -1, 7)), "laser_id 7 appears twice");
  EXPECT_CONTAINS(read("extra.yaml", lasers(17)), "laser_id 16 is out of range");
  EXPECT_CONTAINS(read("count.yaml", lasers(16) + "num_lasers: 32\n"), "num_lasers is 32");
  EXPECT_CONTAINS(read("field.yaml", "lasers:\n- {laser_id: 0, rot_correction: 0.0}\n"), "lasers[0]: missing field 'vert_correction'");
  EXPECT_CONTAINS(read("number.yaml", "lasers:\n- {laser_id: 0, rot_correction: abc, vert_correction: 0}\n"),
                  "field 'rot_correction' is not a number ('abc')");
  EXPECT_CONTAINS(read("syntax.yaml", "lasers: [ {laser_id: 0"), "syntax.yaml: YAML");
  EXPECT_CONTAINS(read("nolasers.yaml", "num_lasers: 16\n"), "missing field 'lasers'");
  // A document of another shape (found by fuzz_velodyne_calibration): yaml-cpp's own exception must not escape.
  const std::string scalar = read("scalar.yaml", "distance_resolulaser_idistance_0re");
  EXPECT_EQ(scalar.find("(not an InputError)"), std::string::npos) << scalar;
  EXPECT_CONTAINS(scalar, "scalar.yaml");
  EXPECT_CONTAINS(read("huge.yaml", "lasers:\n- {laser_id: 6.77e9, rot_correction: 0, vert_correction: 0}\n"), "is no index");
  EXPECT_CONTAINS(test::errorOf([] { readVelodyneCalibration("/nonexistent/calib.yaml", VelodyneModel::kVlp16); }),
                  "/nonexistent/calib.yaml: cannot open");
}

TEST_F(velodyne_VelodyneCalibrationErrors, OptionalFieldsDefault) {
  const auto file = writeText("plain.yaml", lasers(16) + "distance_resolution: 0.004\n");
  const auto calibration = readVelodyneCalibration(file, VelodyneModel::kVlp16);
  EXPECT_DOUBLE_EQ(calibration.distance_resolution_m, 0.004);
  EXPECT_DOUBLE_EQ(calibration.lasers[3].vert_offset_correction_m, 0.0);
  EXPECT_DOUBLE_EQ(calibration.lasers[3].horiz_offset_correction_m, 0.0);
}

}  // namespace
}  // namespace rivermap::velodyne
