// The onboard runtime's parts, each against values built by hand: packets put back in firing order, the
// sensor clock (PPS hour from the echoed $GPRMC, host anchoring, jumps), the boat's configuration file and
// the fused pose as NMEA 0183 read back by the project's own NMEA decoder.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <list>
#include <thread>

#include "client/onboard/boat_config.hpp"
#include "client/onboard/event_log.hpp"
#include "client/onboard/gnss_receiver.hpp"
#include "client/onboard/lidar_clock.hpp"
#include "client/onboard/nmea_pose_output.hpp"
#include "client/onboard/packet_reorder.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"
#include "shared/nmea/nmea_decode.hpp"
#include "shared/nmea/nmea_sentence.hpp"

namespace rivermap::onboard {
namespace {

namespace fs = std::filesystem;

// --- PacketReorder -------------------------------------------------------------------------------------

std::vector<std::uint32_t> drain(PacketReorder& reorder) {
  std::vector<std::uint32_t> out;
  while (const HeldPacket* p = reorder.pop(0.0, true)) out.push_back(p->stamp_us);
  return out;
}

TEST(onboard_PacketReorder, ReleasesInStampOrder) {
  PacketReorder reorder(4, 0.003);
  const std::uint8_t bytes[velodyne::kDataPacketSize] = {};
  for (std::uint32_t stamp : {100u, 300u, 200u, 400u}) ASSERT_TRUE(reorder.push(bytes, stamp, 0.0, 0.0));
  EXPECT_EQ(reorder.reordered(), 1u);
  EXPECT_EQ(drain(reorder), (std::vector<std::uint32_t>{100, 200, 300, 400}));
}

TEST(onboard_PacketReorder, HoldsUntilDepthOrAge) {
  PacketReorder reorder(2, 0.003);
  const std::uint8_t bytes[velodyne::kDataPacketSize] = {};
  reorder.push(bytes, 100, 0.0, 10.000);
  reorder.push(bytes, 200, 0.0, 10.001);
  EXPECT_EQ(reorder.pop(10.001), nullptr) << "two held, depth two, the oldest 1 ms old: not due";
  const HeldPacket* aged = reorder.pop(10.0031);
  ASSERT_NE(aged, nullptr);
  EXPECT_EQ(aged->stamp_us, 100u);
  reorder.push(bytes, 300, 0.0, 10.002);
  reorder.push(bytes, 400, 0.0, 10.002);
  const HeldPacket* over_depth = reorder.pop(10.002);
  ASSERT_NE(over_depth, nullptr) << "three held beyond a depth of two";
  EXPECT_EQ(over_depth->stamp_us, 200u);
}

TEST(onboard_PacketReorder, DropsWhatComesAfterANewerOneWasReleased) {
  PacketReorder reorder(4, 0.003);
  const std::uint8_t bytes[velodyne::kDataPacketSize] = {};
  reorder.push(bytes, 500, 0.0, 0.0);
  ASSERT_EQ(drain(reorder), std::vector<std::uint32_t>{500});
  EXPECT_FALSE(reorder.push(bytes, 450, 0.0, 0.0));
  EXPECT_EQ(reorder.tooLate(), 1u);
  EXPECT_TRUE(reorder.push(bytes, 550, 0.0, 0.0));
}

TEST(onboard_PacketReorder, OrdersAcrossTheHour) {
  PacketReorder reorder(4, 0.003);
  const std::uint8_t bytes[velodyne::kDataPacketSize] = {};
  reorder.push(bytes, 200, 0.0, 0.0);            // just after the hour
  reorder.push(bytes, 3599999500u, 0.0, 0.0);    // just before it, arrived late
  EXPECT_EQ(drain(reorder), (std::vector<std::uint32_t>{3599999500u, 200}));
}

// --- LidarClock ----------------------------------------------------------------------------------------

constexpr double kUtc_s = 1683860400.0 + 1234.5678;  // 2023-05-12 03:20:34.5678 UTC

std::uint32_t usPastHour(double utc_s) { return static_cast<std::uint32_t>(std::llround(std::fmod(utc_s, 3600.0) * 1e6)); }

velodyne::PositionPacket lockedPosition(double utc_s) {
  velodyne::PositionPacket p;
  p.pps = velodyne::PpsStatus::kLocked;
  p.stamp_us_past_hour = usPastHour(utc_s);
  // 03:20:34 on 12 May 2023; the clock takes its hour and day from here.
  p.nmea = nmea::withChecksum("GPRMC,032034,A,3541.0645,N,13946.6831,E,5.0,262.0,120523,,,A");
  return p;
}

TEST(onboard_LidarClock, PpsLockedTakesTheHourFromTheEchoedRmcNotTheHost) {
  LidarClock clock;
  const double host_wrong_by_s = 3.0 * 60.0 + 7.0;  // the host's clock is minutes off; the hour is still right
  clock.position(lockedPosition(kUtc_s), kUtc_s + host_wrong_by_s);
  ASSERT_TRUE(clock.ppsLocked());
  EXPECT_NEAR(clock.stamp_s(usPastHour(kUtc_s + 0.01), kUtc_s + 0.01 + host_wrong_by_s), kUtc_s + 0.01, 1e-6);
  EXPECT_NEAR(clock.offset_s(), -host_wrong_by_s, 1e-3) << "the offset against the host is measured and reported";
}

TEST(onboard_LidarClock, FreeRunningSensorIsAnchoredToTheHostAtItsFirstPacket) {
  LidarClock clock;
  const std::uint32_t first_us = 17000000;  // the sensor's own count since power-on
  const double host_s = kUtc_s;
  EXPECT_NEAR(clock.stamp_s(first_us, host_s), host_s, 1e-9);
  EXPECT_NEAR(clock.stamp_s(first_us + 1500, host_s + 0.0016), host_s + 0.0015, 1e-9) << "the sensor's spacing, not the host's";
  EXPECT_FALSE(clock.ppsLocked());
}

TEST(onboard_LidarClock, AJumpThatLastsIsCountedAndTakenOut) {
  LidarClock clock;
  clock.position(lockedPosition(kUtc_s), kUtc_s);
  double t = kUtc_s;
  for (int i = 0; i < 50; ++i, t += 0.001) EXPECT_NEAR(clock.stamp_s(usPastHour(t), t), t, 1e-6);
  const double jump_s = 2.5;
  double last_s = 0.0;
  for (int i = 0; i < 50; ++i, t += 0.001) last_s = clock.stamp_s(usPastHour(t + jump_s), t);
  EXPECT_EQ(clock.jumps(), 1u);
  EXPECT_NEAR(last_s, t - 0.001, 1e-3) << "after the jump the sweeps keep the host's (and the GNSS epochs') timeline";
}

TEST(onboard_LidarClock, OneLateDeliveryIsNotAJump) {
  LidarClock clock;
  clock.position(lockedPosition(kUtc_s), kUtc_s);
  double t = kUtc_s;
  for (int i = 0; i < 30; ++i, t += 0.001) clock.stamp_s(usPastHour(t), t);
  EXPECT_NEAR(clock.stamp_s(usPastHour(t), t + 0.5), t, 1e-6) << "the host stalled half a second on one packet";
  t += 0.001;
  for (int i = 0; i < 30; ++i, t += 0.001) EXPECT_NEAR(clock.stamp_s(usPastHour(t), t), t, 1e-6);
  EXPECT_EQ(clock.jumps(), 0u);
}

// --- BoatConfig ----------------------------------------------------------------------------------------

class onboard_BoatConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("onboard_config_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  std::string errorOf(const fs::path& path) {
    try {
      readBoatConfig(path);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  }
  static std::string minimal() {
    return "boat_id: b7\n"
           "map_frame: {kind: local_enu, origin: {latitude_deg: 35.684, longitude_deg: 139.774, height_ellipsoidal_m: 38},"
           " geoid_separation_m: 36.7}\n"
           "lidars:\n"
           "  - {name: vlp32c, model: VLP-32C, role: odometry, data_port: 2368, position_port: 8308}\n";
  }
  fs::path dir_;
};

TEST_F(onboard_BoatConfig, WhatIsWrittenReadsBackTheSame) {
  BoatConfig c = readBoatConfig(write("min.yaml", minimal()));
  c.water_level_m = -1.25;
  BoatLidar diagonal;
  diagonal.name = "vlp16", diagonal.model = "VLP-16", diagonal.data_port = 2370, diagonal.position_port = 8310;
  diagonal.T_body_sensor.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  diagonal.T_body_sensor.translation() = Eigen::Vector3d(0.6, 0.0, 1.6);
  c.lidars.push_back(diagonal);
  c.T_body_antenna.translation() = Eigen::Vector3d(-0.8, 0.3, 2.4);
  c.gnss.gpsd.port = "2950";
  c.upload_every = 50;
  c.dds_domain = 7;
  c.nmea_output.udp = "127.0.0.1:10110";
  c.nmea_output.talker = "GP";
  c.recording_folder = "/var/lib/rivermap/recordings";
  c.recording_budget_gb = 12.5;
  writeBoatConfig(dir_ / "round.yaml", c);
  const BoatConfig r = readBoatConfig(dir_ / "round.yaml");
  EXPECT_EQ(r.boat_id, "b7");
  EXPECT_DOUBLE_EQ(r.water_level_m, -1.25);
  ASSERT_EQ(r.lidars.size(), 2u);
  EXPECT_EQ(r.odometryLidar().name, "vlp32c");
  EXPECT_EQ(r.lidars[1].model, "VLP-16");
  EXPECT_EQ(r.lidars[1].data_port, 2370);
  EXPECT_TRUE(r.lidars[1].T_body_sensor.isApprox(diagonal.T_body_sensor, 1e-9));
  EXPECT_TRUE(r.T_body_antenna.isApprox(c.T_body_antenna, 1e-9));
  EXPECT_EQ(r.gnss.gpsd.port, "2950");
  EXPECT_EQ(r.upload_every, 50u);
  EXPECT_EQ(r.dds_domain, 7);
  EXPECT_EQ(r.nmea_output.udp, "127.0.0.1:10110");
  EXPECT_EQ(r.nmea_output.talker, "GP");
  EXPECT_EQ(r.recording_folder, c.recording_folder);
  EXPECT_DOUBLE_EQ(r.recording_budget_gb, 12.5);
  EXPECT_EQ(r.projection.kind, c.projection.kind);
  EXPECT_DOUBLE_EQ(r.projection.origin.latitude_deg, 35.684);
}

TEST_F(onboard_BoatConfig, AnUnknownFieldIsNamedWithItsFile) {
  const auto path = write("typo.yaml", minimal() + "shore: {upload_evry: 10}\n");
  const std::string error = errorOf(path);
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  EXPECT_NE(error.find("shore: unknown field 'upload_evry'"), std::string::npos) << error;
}

TEST_F(onboard_BoatConfig, MistakesNameTheirField) {
  EXPECT_NE(errorOf(write("a.yaml", "boat_id: x\nlidars: []\n")).find("map_frame: required"), std::string::npos);
  std::string no_odometry = minimal();
  no_odometry.replace(no_odometry.find("role: odometry"), 14, "role: other");
  EXPECT_NE(errorOf(write("b.yaml", no_odometry)).find("exactly one LiDAR needs role odometry, 0 have it"), std::string::npos);
  std::string bad_port = minimal();
  bad_port.replace(bad_port.find("data_port: 2368"), 15, "data_port: 70000");
  EXPECT_NE(errorOf(write("c.yaml", bad_port)).find("lidars[0].data_port: 70000 is not a UDP port"), std::string::npos);
  std::string bad_model = minimal();
  bad_model.replace(bad_model.find("VLP-32C"), 7, "OS1-64");
  EXPECT_NE(errorOf(write("d.yaml", bad_model)).find("lidars[0].model: 'OS1-64'"), std::string::npos);
  EXPECT_NE(errorOf(write("e.yaml", minimal() + "gnss: {source: serial}\n")).find("gnss.device: required"), std::string::npos);
  EXPECT_NE(errorOf(write("f.yaml", minimal() + "shore: {upload_every: ten}\n")).find("shore.upload_every: 'ten' has the wrong type"),
            std::string::npos);
  EXPECT_NE(errorOf(write("g.yaml", "boat_id: [unclosed\n")).find("g.yaml"), std::string::npos);
}

TEST(onboard_BoatConfigExample, TheShippedExampleReadsAsItsCommentsSay) {
  const BoatConfig c = readBoatConfig(std::filesystem::path(RIVERMAP_SOURCE_DIR) / "deploy/boat/boat-1.yaml");
  EXPECT_EQ(c.boat_id, "boat-1");
  ASSERT_EQ(c.lidars.size(), 2u);
  EXPECT_EQ(c.odometryLidar().name, "vlp32c");
  EXPECT_EQ(c.lidars[1].data_port, 2369);
  EXPECT_EQ(c.lidars[1].position_port, 8309);
  EXPECT_NEAR(c.lidars[1].T_body_sensor.translation().x(), 0.6, 1e-12);
  EXPECT_EQ(c.gnss.kind, LiveGnssSettings::Kind::kGpsd);
  EXPECT_EQ(c.upload_every, 100u);
  EXPECT_EQ(c.recording_folder, "/var/lib/rivermap/recording");
  EXPECT_DOUBLE_EQ(c.recording_budget_gb, 20.0);
  EXPECT_EQ(c.nmea_output.udp, "192.168.1.20:10110");
}

// --- NmeaPoseOutput ------------------------------------------------------------------------------------

geo::ProjectionSpec tokyoFrame() {
  geo::ProjectionSpec spec;
  spec.kind = geo::ProjectionKind::kLocalEnu;
  spec.origin = {35.684, 139.774, 38.0};
  spec.geoid_separation_m = 36.7;
  return spec;
}

BoatPoseSample poseAt(BoatMode mode, double correction_age_s) {
  BoatPoseSample pose;
  pose.stamp_s = kUtc_s;
  pose.mode = mode;
  pose.last_correction_age_s = correction_age_s;
  pose.gnss_quality = 2;
  pose.T_map_body.translation() = Eigen::Vector3d(100.0, 200.0, 0.5);
  pose.T_map_body.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // facing map north
  pose.speed_mps = 2.5;
  pose.course_rad = 0.0;  // moving map east
  return pose;
}

nmea::Fields fieldsOf(const std::string& sentence, const std::string& type) {
  EXPECT_TRUE(nmea::hasValidChecksum(sentence)) << sentence;
  static std::list<std::string> keep;  // the fields view into the sentence; a list never moves it
  keep.push_back(sentence);
  const auto split = nmea::splitSentence(keep.back());
  EXPECT_TRUE(split && split->type == type) << sentence;
  return split ? split->fields : nmea::Fields{};
}

TEST(onboard_NmeaPoseOutput, SentencesCarryThePoseBack) {
  NmeaOutputSettings settings;
  const NmeaPoseOutput out(settings, tokyoFrame());
  const auto sentences = out.sentences(poseAt(BoatMode::kOutdoor, -1.0));
  ASSERT_EQ(sentences.size(), 3u);
  const auto gga = nmea::decodeGga(fieldsOf(sentences[0], "GGA"));
  const geo::Geodetic expected = geo::MapProjection(tokyoFrame()).toGeodetic(Eigen::Vector3d(100.0, 200.0, 0.5));
  EXPECT_NEAR(gga.latitude_deg, expected.latitude_deg, 1e-7);
  EXPECT_NEAR(gga.longitude_deg, expected.longitude_deg, 1e-7);
  EXPECT_EQ(gga.kind, nmea::SolutionKind::kRtkFixed);
  EXPECT_NEAR(gga.time_of_day_s, std::fmod(kUtc_s, 86400.0), 0.01);
  const auto rmc = nmea::decodeRmc(fieldsOf(sentences[1], "RMC"));
  EXPECT_NEAR(rmc.speed_mps, 2.5, 0.01);
  EXPECT_NEAR(rmc.course_deg, 90.0, 0.1) << "map east is a course of 90 deg true (no grid convergence near the origin)";
  const auto hdt = nmea::decodeHdt(fieldsOf(sentences[2], "HDT"));
  EXPECT_NEAR(std::fmod(hdt.heading_deg + 360.0, 360.0), 0.0, 0.1) << "facing map north is a true heading of 0 deg";
}

TEST(onboard_NmeaPoseOutput, QualitySaysWhatBacksThePose) {
  const NmeaPoseOutput out(NmeaOutputSettings{}, tokyoFrame());
  const auto quality = [&](BoatMode mode, double age_s) {
    const auto s = out.sentences(poseAt(mode, age_s));
    return s.empty() ? nmea::SolutionKind::kNone : nmea::decodeGga(fieldsOf(s[0], "GGA")).kind;
  };
  EXPECT_EQ(quality(BoatMode::kOutdoor, -1), nmea::SolutionKind::kRtkFixed);
  EXPECT_EQ(quality(BoatMode::kIndoor, 5.0), nmea::SolutionKind::kRtkFloat) << "a fresh shore correction";
  EXPECT_EQ(quality(BoatMode::kIndoor, 45.0), nmea::SolutionKind::kDeadReckoning) << "a stale one";
  EXPECT_EQ(quality(BoatMode::kIndoor, -1.0), nmea::SolutionKind::kDeadReckoning) << "none yet";
  EXPECT_EQ(quality(BoatMode::kGnssOnly, -1), nmea::SolutionKind::kDgps) << "the receiver's own (quality 2 here)";
  EXPECT_TRUE(out.sentences(poseAt(BoatMode::kLost, -1)).empty());
  EXPECT_TRUE(out.sentences(poseAt(BoatMode::kInitializing, -1)).empty());
}

TEST(onboard_NmeaPoseOutput, SendsEachSentenceAsALineOverUdp) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  socklen_t length = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  timeval timeout{2, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  NmeaOutputSettings settings;
  settings.udp = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));
  NmeaPoseOutput out(settings, tokyoFrame());
  out.publish(poseAt(BoatMode::kOutdoor, -1.0));
  std::vector<std::string> lines;
  char buffer[512];
  for (int i = 0; i < 3; ++i) {
    const ssize_t n = ::recv(fd, buffer, sizeof(buffer), 0);
    ASSERT_GT(n, 2) << "datagram " << i << " did not come";
    lines.emplace_back(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  for (const auto& line : lines) {
    EXPECT_EQ(line.substr(line.size() - 2), "\r\n");
    EXPECT_TRUE(nmea::hasValidChecksum(std::string(nmea::trimLineEnd(line)))) << line;
  }
  EXPECT_EQ(lines[0].substr(3, 3), "GGA");
  EXPECT_EQ(lines[1].substr(3, 3), "RMC");
  EXPECT_EQ(lines[2].substr(3, 3), "HDT");
  EXPECT_EQ(out.sent(), 3u);
  EXPECT_EQ(out.errors(), 0u);
}

TEST(onboard_NmeaPoseOutput, ABadAddressIsNamed) {
  NmeaOutputSettings settings;
  settings.udp = "plotter:10110";
  try {
    NmeaPoseOutput out(settings, tokyoFrame());
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("'plotter:10110': expected IPV4:PORT"), std::string::npos) << error.what();
  }
}


TEST(onboard_EventLog, EveryFieldReadsBackAsTheSameDouble) {
  nmea::GnssFix fix;
  fix.stamp_s = 1683860400.2, fix.kind = nmea::SolutionKind::kRtkFloat, fix.latitude_deg = 35.684407295;
  fix.longitude_deg = 139.77804523200001, fix.altitude_msl_m = 3.7644, fix.geoid_separation_m = 36.7;
  fix.satellites_used = 17, fix.gst_rms_m = 0.025, fix.sigma_latitude_m = 0.0210000001, fix.speed_mps = 2.603;
  fix.course_deg = 261.6828, fix.talker = "GN";  // hdop, dgps age, altitude sigma, heading: not given (NaN)
  const std::string lidar = "vlp32c";
  const double sweep_stamp_s = 1683860403.1000004;  // not a whole microsecond: every bit must survive
  const auto path = std::filesystem::temp_directory_path() / ("rivermap_event_log_" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(path);
    std::string line;
    out << eventLogHeader();
    formatEventRow(-0.000024, nullptr, 0.0, &fix, line);
    out << line;
    formatEventRow(3.192123, &lidar, sweep_stamp_s, nullptr, line);
    out << line;
  }
  const auto events = readEventLog(path);
  std::filesystem::remove(path);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_FALSE(events[0].sweep);
  EXPECT_NEAR(events[0].host_s, -0.000024, 1e-9);
  const nmea::GnssFix& back = events[0].fix;
  EXPECT_EQ(back.stamp_s, fix.stamp_s);
  EXPECT_EQ(back.kind, fix.kind);
  EXPECT_EQ(back.latitude_deg, fix.latitude_deg);
  EXPECT_EQ(back.longitude_deg, fix.longitude_deg);
  EXPECT_EQ(back.altitude_msl_m, fix.altitude_msl_m);
  EXPECT_EQ(back.satellites_used, 17);
  EXPECT_EQ(back.sigma_latitude_m, fix.sigma_latitude_m);
  EXPECT_EQ(back.speed_mps, fix.speed_mps);
  EXPECT_EQ(back.course_deg, fix.course_deg);
  EXPECT_TRUE(std::isnan(back.hdop) && std::isnan(back.sigma_altitude_m) && std::isnan(back.heading_deg));
  EXPECT_EQ(back.talker, "GN");
  EXPECT_TRUE(events[1].sweep);
  EXPECT_EQ(events[1].lidar, "vlp32c");
  EXPECT_EQ(events[1].stamp_s, sweep_stamp_s);
}

TEST(onboard_EventLog, AMalformedLineIsNamedWithItsField) {
  const auto path = std::filesystem::temp_directory_path() / ("rivermap_event_log_bad_" + std::to_string(::getpid()) + ".csv");
  const auto readWith = [&](const std::string& row) {
    std::ofstream(path) << eventLogHeader() << row << "\n";
    try {
      readEventLog(path);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string tail = ",,,,,,,,,,,,,,,,";
  EXPECT_NE(readWith("1.0,sweep,vlp32c,abc" + tail).find("line 2: field stamp_s"), std::string::npos);
  EXPECT_NE(readWith("1.0,turn,vlp32c,1683860403" + tail).find("field event"), std::string::npos);
  EXPECT_NE(readWith("1.0,sweep,,1683860403" + tail).find("field lidar"), std::string::npos);
  EXPECT_NE(readWith("1.0,gnss,,1683860400,9,35.6,139.7,3,36,-1,nan,nan,nan,nan,nan,nan,nan,nan,nan,GN").find("field kind"),
            std::string::npos);
  EXPECT_NE(readWith("1.0,sweep,vlp32c").find("expected 20 fields, found 3"), std::string::npos);
  std::ofstream(path) << "stamp_s,mode\n";
  EXPECT_THROW(readEventLog(path), InputError);
  std::filesystem::remove(path);
  EXPECT_THROW(readEventLog(path), InputError) << "a missing file";
}

// An epoch's sentences straddling the runtime's polls: the epoch is complete epoch_quiet_s after its last
// sentence, GST included, and is not cut at its first because the device was quiet before it.
TEST(onboard_GnssReceiver, AnEpochIsCompleteOnlyAfterItsLastSentence) {
  const fs::path fifo = fs::temp_directory_path() / ("rivermap_gnss_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  LiveGnssSettings settings;
  settings.kind = LiveGnssSettings::Kind::kSerial;
  settings.serial.device = fifo;
  settings.epoch_quiet_s = 0.05;
  GnssReceiver receiver(settings);
  std::vector<GnssEpoch> epochs;
  receiver.poll(0.01, epochs);  // opens the FIFO
  const int writer = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(writer, 0);
  const auto send = [&](const std::string& body) {
    const std::string line = nmea::withChecksum(body) + "\r\n";
    ASSERT_EQ(::write(writer, line.data(), line.size()), static_cast<ssize_t>(line.size()));
  };
  receiver.poll(0.06, epochs);  // quiet before the epoch: that is not the epoch's quiet
  send("GNGGA,032034.00,3541.06448662,N,13946.68305707,E,4,13,1.27,3.7250,M,36.7000,M,1.0,");
  send("GNRMC,032034.00,A,3541.06448662,N,13946.68305707,E,5.0,261.9,120523,,,R");
  receiver.poll(0.03, epochs);
  EXPECT_TRUE(epochs.empty()) << "30 ms after its position: the epoch's GST may still come";
  send("GNGST,032034.00,0.025,0.021,0.021,0.0,0.021,0.022,0.07");
  const double gst_sent_s = steadySeconds();
  for (int i = 0; i < 8; ++i) receiver.poll(0.025, epochs);
  ::close(writer);
  fs::remove(fifo);
  ASSERT_EQ(epochs.size(), 1u) << "one epoch, not its position and its accuracy apart";
  EXPECT_EQ(epochs[0].fix.kind, nmea::SolutionKind::kRtkFixed);
  EXPECT_NEAR(epochs[0].fix.sigma_latitude_m, 0.021, 1e-9);
  EXPECT_NEAR(epochs[0].fix.sigma_longitude_m, 0.022, 1e-9);
  EXPECT_GE(epochs[0].received_host_s - gst_sent_s, 0.05) << "completed once quiet after the GST, not before";
}

}  // namespace
}  // namespace rivermap::onboard
