// Dataset module: manifest and frame index round trips and their errors; PassDataset::open naming what is
// missing.
#include <gtest/gtest.h>

#include <functional>

#include "shared/core/input_error.hpp"
#include "shared/dataset/frame_index.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/dataset/pass_manifest.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::dataset {
namespace {

using test::errorOf;

namespace fs = std::filesystem;
using dataset_manifest = test::TempDirTest;
using dataset_frame_index = test::TempDirTest;
using dataset_pass = test::TempDirTest;



Eigen::Isometry3d pose(double x, double y, double z, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
  return T;
}

PassManifest sampleManifest() {
  PassManifest m;
  m.scenario = "tiny";
  m.pass = "navigation";
  m.direction = "downstream";
  m.start_utc = "2023-08-30T00:00:00Z";
  m.start_stamp_s = 1693353600.0;
  m.end_stamp_s = 1693353742.125;
  m.water_level_m = 0.3;
  m.projection.kind = geo::ProjectionKind::kLocalEnu;
  m.projection.origin = {35.684, 139.774, 38.0};
  m.projection.geoid_separation_m = 36.7;
  m.lidars.push_back({"vlp32c", "VLP-32C", 10.0, pose(0, 0, 1.8, 0.0, Eigen::Vector3d::UnitZ()), "lidar/vlp32c",
                      "ground_truth/T_map_vlp32c.tum"});
  m.lidars.push_back({"vlp16", "VLP-16", 10.0, pose(0.6, 0, 1.6, M_PI / 4, Eigen::Vector3d::UnitY()), "lidar/vlp16",
                      "ground_truth/T_map_vlp16.tum"});
  m.gnss.rate_hz = 5.0;
  m.gnss.T_body_antenna = pose(-0.8, 0.3, 2.4, 0.1, Eigen::Vector3d(1, 2, 3));
  m.gnss.log = "gnss/gnss.nmea";
  m.gnss.ground_truth = "ground_truth/T_map_antenna.tum";
  m.body_ground_truth = "ground_truth/T_map_body.tum";
  m.labels = "labels.csv";
  m.gnss_truth = "ground_truth/gnss_epochs.csv";
  m.world = "../world.json";
  m.seed = 7;
  return m;
}

TEST_F(dataset_manifest, RoundTrip) {
  const PassManifest m = sampleManifest();
  writeManifest(path("manifest.json"), m);
  const PassManifest r = readManifest(path("manifest.json"));
  EXPECT_EQ(r.format_version, kFormatVersion);
  EXPECT_EQ(r.scenario, m.scenario);
  EXPECT_EQ(r.pass, m.pass);
  EXPECT_EQ(r.direction, m.direction);
  EXPECT_EQ(r.start_utc, m.start_utc);
  EXPECT_DOUBLE_EQ(r.start_stamp_s, m.start_stamp_s);
  EXPECT_DOUBLE_EQ(r.end_stamp_s, m.end_stamp_s);
  EXPECT_DOUBLE_EQ(r.water_level_m, m.water_level_m);
  EXPECT_EQ(r.projection.kind, m.projection.kind);
  EXPECT_DOUBLE_EQ(r.projection.origin.latitude_deg, 35.684);
  EXPECT_DOUBLE_EQ(r.projection.origin.longitude_deg, 139.774);
  EXPECT_DOUBLE_EQ(r.projection.geoid_separation_m, 36.7);
  ASSERT_EQ(r.lidars.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r.lidars[i].name, m.lidars[i].name);
    EXPECT_EQ(r.lidars[i].model, m.lidars[i].model);
    EXPECT_DOUBLE_EQ(r.lidars[i].rate_hz, m.lidars[i].rate_hz);
    EXPECT_EQ(r.lidars[i].frames_dir, m.lidars[i].frames_dir);
    EXPECT_EQ(r.lidars[i].ground_truth, m.lidars[i].ground_truth);
    EXPECT_LT((r.lidars[i].T_body_sensor.matrix() - m.lidars[i].T_body_sensor.matrix()).norm(), 1e-12);
  }
  EXPECT_LT((r.gnss.T_body_antenna.matrix() - m.gnss.T_body_antenna.matrix()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.gnss.rate_hz, 5.0);
  EXPECT_EQ(r.gnss.log, m.gnss.log);
  EXPECT_EQ(r.gnss.ground_truth, m.gnss.ground_truth);
  EXPECT_EQ(r.body_ground_truth, m.body_ground_truth);
  EXPECT_EQ(r.labels, m.labels);
  EXPECT_EQ(r.gnss_truth, m.gnss_truth);
  EXPECT_EQ(r.world, m.world);
  EXPECT_EQ(r.seed, 7u);
  // The lever arm by hand: sensor minus antenna translation in the body frame.
  EXPECT_LT((r.leverArmAntennaToLidar_m("vlp16") - Eigen::Vector3d(1.4, -0.3, -0.8)).norm(), 1e-12);
  EXPECT_CONTAINS(errorOf([&] { r.lidar("hdl32"); }), "hdl32");
}

class dataset_manifest_errors : public test::TempDirTest {
 protected:
  std::string written() {
    writeManifest(path("good.json"), sampleManifest());
    std::ifstream in(path("good.json"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  std::string errorFor(const std::string& text) {
    const auto file = writeText("manifest.json", text);
    return errorOf([&] { readManifest(file); });
  }
  static std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
};

TEST_F(dataset_manifest_errors, EachMistakeIsNamed) {
  const std::string good = written();
  EXPECT_CONTAINS(errorFor(good), "(no InputError)");  // the edits below are the only problems
  const std::string malformed = errorFor(good.substr(0, good.size() / 2));
  EXPECT_CONTAINS(malformed, "manifest.json");
  EXPECT_CONTAINS(malformed, "JSON");
  EXPECT_CONTAINS(errorFor(replaced(good, "\"pass\": \"navigation\"", "\"pas\": \"navigation\"")), "'pass'");
  EXPECT_CONTAINS(errorFor(replaced(good, "\"seed\": 7", "\"seed\": \"seven\"")), "'seed'");
  // A number beyond a double (found by fuzz_text_files): nlohmann's out_of_range must not escape.
  const std::string overflow = errorFor(replaced(good, "\"seed\": 7", "\"seed\": 0.5e5860349"));
  EXPECT_CONTAINS(overflow, "manifest.json: not valid JSON");
  EXPECT_CONTAINS(errorFor(replaced(good, "\"format_version\": 1", "\"format_version\": 2")), "format_version");
  EXPECT_CONTAINS(errorFor(replaced(good, "\"format\": \"rivermap-pass\"", "\"format\": \"other\"")), "format");
  EXPECT_CONTAINS(errorFor(replaced(good, "\"frames_dir\": \"lidar/vlp16\"", "\"frames\": \"lidar/vlp16\"")),
                  "lidars[1]");
  // A quaternion of norm 2 in the first lidar's mounting.
  const size_t q = good.find("\"rotation_xyzw\"");
  ASSERT_NE(q, std::string::npos);
  const size_t open = good.find('[', q), close = good.find(']', q);
  std::string bad_q = good;
  bad_q.replace(open, close - open + 1, "[0.0, 0.0, 0.0, 2.0]");
  const std::string error = errorFor(bad_q);
  EXPECT_CONTAINS(error, "rotation_xyzw");
  EXPECT_CONTAINS(error, "unit");
  const std::string absent = errorOf([&] { readManifest(path("absent.json")); });
  EXPECT_CONTAINS(absent, "absent.json");
  EXPECT_EQ(absent.find("(not an InputError)"), std::string::npos) << absent;
}

TEST_F(dataset_frame_index, RoundTrip) {
  std::vector<FrameEntry> frames;
  for (size_t i = 0; i < 40; ++i) frames.push_back({i, 1683860400.0 + 0.1 * static_cast<double>(i), "f" + std::to_string(i) + ".pcd", 1000 + i});
  writeFrameIndex(path("frames.csv"), frames);
  const auto read = readFrameIndex(path("frames.csv"));
  ASSERT_EQ(read.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(read[i].index, frames[i].index);
    EXPECT_NEAR(read[i].stamp_s, frames[i].stamp_s, 1e-6);
    EXPECT_EQ(read[i].file, frames[i].file);
    EXPECT_EQ(read[i].points, frames[i].points);
  }
  writeFrameIndex(path("empty.csv"), {});
  EXPECT_TRUE(readFrameIndex(path("empty.csv")).empty());
  // CRLF line endings are accepted.
  const auto crlf = writeText("crlf.csv", "index,stamp_s,file,points\r\n0,1.5,a.pcd,3\r\n1,1.6,b.pcd,4\r\n");
  const auto r = readFrameIndex(crlf);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].points, 4u);
}

TEST_F(dataset_frame_index, ErrorsNameLineAndField) {
  const std::string header = "index,stamp_s,file,points\n";
  const auto error = [&](const std::string& body) { return errorOf([&] { readFrameIndex(writeText("f.csv", header + body)); }); };
  const std::string repeated = error("0,10.0,a.pcd,5\n1,10.0,b.pcd,5\n");
  EXPECT_CONTAINS(repeated, "f.csv:3");
  EXPECT_CONTAINS(repeated, "stamp_s");
  EXPECT_CONTAINS(error("0,10.0,a.pcd,5\n1,9.9,b.pcd,5\n"), "stamp_s");
  const std::string traversal = error("0,10.0,../x.pcd,5\n");
  EXPECT_CONTAINS(traversal, "file");
  EXPECT_CONTAINS(traversal, "../x.pcd");
  EXPECT_CONTAINS(error("0,10.0,/etc/x.pcd,5\n"), "file");
  EXPECT_CONTAINS(error("0,10.0,sub/x.pcd,5\n"), "file");
  EXPECT_CONTAINS(error("0,10.0,a.pcd\n"), "f.csv:2");
  EXPECT_CONTAINS(error("0,ten,a.pcd,5\n"), "stamp_s");
  EXPECT_CONTAINS(error("0,10.0,a.pcd,many\n"), "points");
  EXPECT_CONTAINS(errorOf([&] { readFrameIndex(writeText("g.csv", "idx,stamp,file,points\n")); }), "header");
}

class dataset_pass_folder : public test::TempDirTest {
 protected:
  // A minimal complete pass folder: one lidar with two frames.
  fs::path makePass() {
    const fs::path dir = path("pass");
    fs::create_directories(dir / "lidar" / "vlp32c");
    PassManifest m = sampleManifest();
    m.lidars.resize(1);
    m.world = "world.json";
    writeManifest(dir / "manifest.json", m);
    writeFrameIndex(dir / "lidar/vlp32c/frames.csv", {{0, 100.0, "000000.pcd", 1}, {1, 100.1, "000001.pcd", 1}});
    io::LidarCloud cloud{{1.0f, 2.0f, 3.0f, 10.0f, 5, 0.01f}};
    io::writeLidarPcd(dir / "lidar/vlp32c/000000.pcd", cloud);
    io::writeLidarPcd(dir / "lidar/vlp32c/000001.pcd", cloud);
    fs::create_directories(dir / "gnss");
    fs::create_directories(dir / "ground_truth");
    for (const char* f : {"gnss/gnss.nmea", "ground_truth/T_map_vlp32c.tum", "ground_truth/T_map_antenna.tum",
                          "ground_truth/T_map_body.tum", "ground_truth/gnss_epochs.csv", "world.json"})
      std::ofstream(dir / f) << "";
    std::ofstream(dir / "labels.csv") << "stamp_s,cover,monotonous_wall\n100.0,open_sky,0\n100.1,long_cover,1\n";
    return dir;
  }
};

TEST_F(dataset_pass_folder, OpensAndReads) {
  const PassDataset d = PassDataset::open(makePass());
  ASSERT_EQ(d.frames("vlp32c").size(), 2u);
  io::LidarCloud cloud;
  d.loadFrame("vlp32c", 1, cloud);
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud[0].ring, 5);
  EXPECT_FLOAT_EQ(cloud[0].z, 3.0f);
  EXPECT_EQ(d.framePath("vlp32c", 0), path("pass") / "lidar/vlp32c/000000.pcd");
  const auto labels = d.labels();
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[1].cover, CoverKind::kLongCover);
  EXPECT_TRUE(labels[1].monotonous_wall);
  EXPECT_CONTAINS(errorOf([&] { d.framePath("vlp32c", 2); }), "2 frames");
  EXPECT_CONTAINS(errorOf([&] { d.frames("vlp16"); }), "vlp16");
}

TEST_F(dataset_pass_folder, MissingFilesAreNamed) {
  const fs::path dir = makePass();
  fs::remove(dir / "lidar/vlp32c/000001.pcd");
  EXPECT_CONTAINS(errorOf([&] { PassDataset::open(dir); }), "000001.pcd");
  io::writeLidarPcd(dir / "lidar/vlp32c/000001.pcd", {});
  EXPECT_NO_THROW(PassDataset::open(dir));
  for (const char* f : {"gnss/gnss.nmea", "labels.csv", "ground_truth/T_map_vlp32c.tum", "lidar/vlp32c/frames.csv",
                        "manifest.json"}) {
    const fs::path moved = dir / (std::string(f) + ".away");
    fs::rename(dir / f, moved);
    EXPECT_CONTAINS(errorOf([&] { PassDataset::open(dir); }), fs::path(f).filename().string());
    fs::rename(moved, dir / f);
  }
}

// A LiDAR kept as its capture: the manifest keeps its file, calibration and ports; the frame index must give
// offsets ("@<bytes>"), and a missing capture or a frame that is no offset is named. (Decoding the sweeps:
// tests/sim's pass generator test, a whole simulated capture against its PCD sweeps.)
TEST_F(dataset_pass_folder, ACaptureLidarIsCheckedOnOpen) {
  const fs::path dir = makePass();
  PassManifest m = readManifest(dir / "manifest.json");
  m.lidars[0].capture = "lidar/vlp32c/capture.pcap";
  m.lidars[0].data_port = 2370;
  m.lidars[0].position_port = 8310;
  writeManifest(dir / "manifest.json", m);
  const PassManifest read = readManifest(dir / "manifest.json");
  EXPECT_EQ(read.lidars[0].capture, "lidar/vlp32c/capture.pcap");
  EXPECT_EQ(read.lidars[0].calibration, "");
  EXPECT_EQ(read.lidars[0].data_port, 2370);
  EXPECT_EQ(read.lidars[0].position_port, 8310);
  EXPECT_CONTAINS(errorOf([&] { PassDataset::open(dir); }), "capture.pcap");
  std::ofstream(dir / "lidar/vlp32c/capture.pcap") << "not a capture";
  EXPECT_CONTAINS(errorOf([&] { PassDataset::open(dir); }), "capture.pcap");  // libpcap refuses it, named
  m.lidars[0].capture.clear();
  writeManifest(dir / "manifest.json", m);
  writeFrameIndex(dir / "lidar/vlp32c/frames.csv", {{0, 100.0, "@24", 1}, {1, 100.1, "@x9", 1}});
  EXPECT_EQ(captureOffset({0, 100.0, "@24", 1}, "here"), 24u);
  EXPECT_CONTAINS(errorOf([&] { captureOffset({1, 100.1, "@x9", 1}, "here"); }), "@x9");
  EXPECT_CONTAINS(errorOf([&] { captureOffset({1, 100.1, "000001.pcd", 1}, "here"); }), "000001.pcd");
}

}  // namespace
}  // namespace rivermap::dataset
