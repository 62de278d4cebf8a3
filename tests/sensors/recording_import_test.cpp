// The import end to end: real captures become pass folders that PassDataset::open accepts, with one frame per
// decoded sweep; the time rule with a PPS-locked sensor whose position packets carry $GPRMC; a bad calibration
// leaves no folder behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "client/sensors/recording_import.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/nmea/nmea_sentence.hpp"
#include "tests/support/velodyne_packets.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::sensors {
using namespace velodyne;  // packets, decoder, captures
namespace {

namespace fs = std::filesystem;
const std::string kVelodyne = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/";

class sensors_Import : public test::TempDirTest {};

TEST_F(sensors_Import, RealCaptureBecomesAPassFolderWithOneFramePerSweep) {
  ImportSettings settings;
  LidarRecording lidar;
  lidar.name = "vlp16";
  lidar.capture = kVelodyne + "vlp16_example.pcap";
  lidar.calibration = kVelodyne + "params/VLP16db.yaml";
  lidar.T_body_sensor.translation() = Eigen::Vector3d(0.6, 0.0, 1.6);
  settings.lidars.push_back(lidar);
  settings.gnss_log = std::string(RIVERMAP_REAL_DATA_DIR) + "/gnss/nmea-rtk.log";
  settings.output = path("recorded") / "survey";
  const auto summary = importRecording(settings);

  const auto sweeps = readVelodyneSweeps(lidar.capture, lidar.model, readVelodyneCalibration(*lidar.calibration, lidar.model));
  const auto pass = dataset::PassDataset::open(settings.output);
  const auto& frames = pass.frames("vlp16");
  ASSERT_EQ(frames.size(), sweeps.size());
  io::LidarCloud cloud;
  for (size_t i = 0; i < frames.size(); ++i) {
    pass.loadFrame("vlp16", i, cloud);
    ASSERT_EQ(cloud.size(), sweeps[i].cloud.size());
    EXPECT_NEAR(frames[i].stamp_s, sweeps[i].stamp_s, 1e-6);
    EXPECT_FLOAT_EQ(cloud.back().x, sweeps[i].cloud.back().x);
    EXPECT_FLOAT_EQ(cloud.back().t, sweeps[i].cloud.back().t);
  }
  // No PPS: the host clock. The first packet was captured at 1525347606.362040 (pcap record time).
  EXPECT_NEAR(frames[0].stamp_s, 1525347606.362040, 1e-6);
  const auto& m = pass.manifest();
  EXPECT_EQ(m.scenario, "recorded");
  EXPECT_EQ(m.pass, "survey");
  EXPECT_EQ(m.lidars.at(0).model, "VLP-16");
  EXPECT_NEAR(m.lidars[0].rate_hz, 10.0, 0.2);
  EXPECT_TRUE(m.lidars[0].ground_truth.empty());
  EXPECT_TRUE(m.body_ground_truth.empty());
  EXPECT_NEAR(m.leverArmAntennaToLidar_m("vlp16").z(), 1.6, 1e-12);
  EXPECT_EQ(io::readFile(pass.resolve(m.gnss.log)), io::readFile(*settings.gnss_log));
  EXPECT_EQ(summary.gnss_fixes.size(), 122u);
  EXPECT_NEAR(m.projection.origin.latitude_deg, 41.5749, 1e-3);  // the log's first fix
  EXPECT_EQ(summary.overlap_s, 0.0);  // a 2018 capture and a 2020 log: said so
  ASSERT_FALSE(summary.warnings.empty());
  EXPECT_CONTAINS(summary.warnings[0], "do not overlap");
  for (const auto& entry : fs::directory_iterator(path("recorded")))
    EXPECT_EQ(entry.path().filename(), "survey") << "a partial folder was left behind";
}

// A PPS-locked sensor whose position packets carry $GPRMC 12:00:05 on 2023-05-12: data packets 5.2 s past
// the hour are at 12:00:05.2 UTC, whatever the capturing host's clock said (here: a day off).
TEST_F(sensors_Import, PpsLockedSensorTakesTheHourFromItsRmc) {
  const fs::path capture = path("synced.pcap");
  const std::string rmc = nmea::withChecksum("GPRMC,120005,A,3541.0000,N,13946.0000,E,0.0,0.0,120523,,,A");
  {
    fake::PcapWriter writer(capture);
    const double host_s = 1683892805.0 + 86400.0;
    writer.frame(host_s, fake::udpFrame(8308, fake::positionPacket(5000000, 2, rmc)));
    for (int k = 0; k < 40; ++k) {
      fake::DataPacketSpec spec;
      spec.azimuth0 = static_cast<std::uint16_t>((34000 + 480 * k) % 36000);
      spec.stamp_us = static_cast<std::uint32_t>(5200000 + 1327 * k);
      writer.frame(host_s + 0.2 + 0.001327 * k, fake::udpFrame(2368, fake::dataPacket(spec)));
    }
  }
  ImportSettings settings;
  settings.lidars.push_back({"vlp16", VelodyneModel::kVlp16, capture, std::nullopt, Eigen::Isometry3d::Identity()});
  settings.output = path("synced");
  const auto summary = importRecording(settings);
  EXPECT_EQ(summary.lidars.at(0).clock, LidarClock::kGnss);
  EXPECT_CONTAINS(summary.lidars[0].clock_reason, "$GPRMC");
  EXPECT_EQ(summary.gnss_source, "position packets of vlp16");
  const auto pass = dataset::PassDataset::open(settings.output);
  const double noon_2023_05_12 = 1683892800.0;
  EXPECT_NEAR(pass.frames("vlp16").at(0).stamp_s, noon_2023_05_12 + 5.2, 1e-6);
  EXPECT_EQ(io::readFile(pass.resolve("gnss/gnss.nmea")), rmc + "\r\n");
  EXPECT_GT(summary.overlap_s, -1.0);
}

TEST_F(sensors_Import, BadCalibrationFailsAndLeavesNoFolder) {
  std::string yaml = "lasers:\n";
  for (int id = 0; id < 16; ++id)
    if (id != 9) yaml += "- {laser_id: " + std::to_string(id) + ", rot_correction: 0, vert_correction: 0}\n";
  ImportSettings settings;
  settings.lidars.push_back({"vlp16", VelodyneModel::kVlp16, kVelodyne + "vlp16_example.pcap", writeText("bad.yaml", yaml),
                             Eigen::Isometry3d::Identity()});
  settings.output = path("out") / "pass";
  const std::string error = test::errorOf([&] { importRecording(settings); });
  EXPECT_CONTAINS(error, "bad.yaml");
  EXPECT_CONTAINS(error, "laser_id 9 is missing");
  EXPECT_FALSE(fs::exists(settings.output));
  settings.lidars[0].calibration.reset();
  settings.lidars[0].name = "bad/name";
  EXPECT_CONTAINS(test::errorOf([&] { importRecording(settings); }), "LiDAR name 'bad/name'");
}

}  // namespace
}  // namespace rivermap::sensors
