// Compatibility with the real tool: PCL reads what we write, and we read what PCL writes in all three encodings.
// PCL is the reference here only; no rivermap library includes it.
#define PCL_NO_PRECOMPILE
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <random>

#include "shared/io/lidar_pcd.hpp"
#include "tests/support/test_support.hpp"

// The point type of the ROS Velodyne driver: its PCD files carry ring and a per-point "time".
namespace rivermap_test {
struct EIGEN_ALIGN16 VelodynePoint {
  PCL_ADD_POINT4D;
  float intensity;
  std::uint16_t ring;
  float time;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
}  // namespace rivermap_test
POINT_CLOUD_REGISTER_POINT_STRUCT(rivermap_test::VelodynePoint,
                                  (float, x, x)(float, y, y)(float, z, z)(float, intensity, intensity)(
                                      std::uint16_t, ring, ring)(float, time, time))

namespace rivermap::io {
namespace {

using PcdPclTest = test::TempDirTest;

LidarCloud randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> metres(-80.0f, 80.0f);
  LidarCloud cloud(n);
  for (auto& p : cloud) {
    p.x = metres(rng), p.y = metres(rng), p.z = metres(rng);
    p.intensity = static_cast<float>(rng() % 256);
    p.ring = static_cast<std::uint16_t>(rng() % 32);
    p.t = static_cast<float>(rng() % 1000) * 1e-4f;
  }
  return cloud;
}

/// Values on a 1/4 grid, so that PCL's ASCII output (8 significant digits) is exact too.
pcl::PointCloud<pcl::PointXYZI> pclCloud(std::size_t width, std::size_t height, unsigned seed) {
  std::mt19937 rng(seed);
  const auto quarter = [&] { return static_cast<float>(static_cast<int>(rng() % 4000) - 2000) * 0.25f; };
  pcl::PointCloud<pcl::PointXYZI> cloud;
  cloud.width = static_cast<std::uint32_t>(width);
  cloud.height = static_cast<std::uint32_t>(height);
  cloud.is_dense = true;
  cloud.resize(width * height);
  for (auto& p : cloud) p.x = quarter(), p.y = quarter(), p.z = quarter(), p.intensity = quarter();
  return cloud;
}

void expectSameAsPcl(const pcl::PointCloud<pcl::PointXYZI>& expected, const LidarCloud& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_EQ(expected[i].x, actual[i].x) << "point " << i;
    EXPECT_EQ(expected[i].y, actual[i].y) << "point " << i;
    EXPECT_EQ(expected[i].z, actual[i].z) << "point " << i;
    EXPECT_EQ(expected[i].intensity, actual[i].intensity) << "point " << i;
    EXPECT_EQ(actual[i].ring, 0) << "point " << i;
    EXPECT_EQ(actual[i].t, 0.0f) << "point " << i;
  }
}

TEST_F(PcdPclTest, PclReadsOurSweep) {
  const LidarCloud ours = randomCloud(3000, 11);
  writeLidarPcd(path("sweep.pcd"), ours);
  pcl::PointCloud<pcl::PointXYZI> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZI>(path("sweep.pcd").string(), theirs), 0);
  ASSERT_EQ(theirs.size(), ours.size());
  EXPECT_EQ(theirs.height, 1u);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    EXPECT_EQ(theirs[i].x, ours[i].x) << "point " << i;
    EXPECT_EQ(theirs[i].y, ours[i].y) << "point " << i;
    EXPECT_EQ(theirs[i].z, ours[i].z) << "point " << i;
    EXPECT_EQ(theirs[i].intensity, ours[i].intensity) << "point " << i;
  }
}

TEST_F(PcdPclTest, PclReadsRingAndTimeOfOurSweep) {
  const LidarCloud ours = randomCloud(100, 12);
  writeLidarPcd(path("sweep.pcd"), ours);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(path("sweep.pcd").string(), blob), 0);
  ASSERT_EQ(blob.fields.size(), 6u);
  EXPECT_EQ(blob.fields[4].name, "ring");
  EXPECT_EQ(blob.fields[4].datatype, pcl::PCLPointField::UINT16);
  EXPECT_EQ(blob.fields[5].name, "t");
  ASSERT_EQ(blob.data.size(), ours.size() * blob.point_step);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    std::uint16_t ring = 0;
    float t = 0;
    std::memcpy(&ring, &blob.data[i * blob.point_step + blob.fields[4].offset], sizeof ring);
    std::memcpy(&t, &blob.data[i * blob.point_step + blob.fields[5].offset], sizeof t);
    EXPECT_EQ(ring, ours[i].ring);
    EXPECT_EQ(t, ours[i].t);
  }
}

TEST_F(PcdPclTest, PclReadsOurMapCloud) {
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {-4.5f, 5.25f, -6e3f}};
  writeXyzPcd(path("tile.pcd"), points);
  pcl::PointCloud<pcl::PointXYZ> theirs;
  ASSERT_EQ(pcl::io::loadPCDFile<pcl::PointXYZ>(path("tile.pcd").string(), theirs), 0);
  ASSERT_EQ(theirs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(theirs[i].getVector3fMap(), points[i]);
}

TEST_F(PcdPclTest, WeReadPclBinary) {
  const auto cloud = pclCloud(500, 1, 13);
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("b.pcd").string(), cloud), 0);
  expectSameAsPcl(cloud, readLidarPcd(path("b.pcd")));
}

TEST_F(PcdPclTest, WeReadPclAscii) {
  const auto cloud = pclCloud(500, 1, 14);
  ASSERT_EQ(pcl::io::savePCDFileASCII(path("a.pcd").string(), cloud), 0);
  expectSameAsPcl(cloud, readLidarPcd(path("a.pcd")));
}

TEST_F(PcdPclTest, WeReadPclBinaryCompressed) {
  const auto cloud = pclCloud(500, 1, 15);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path("c.pcd").string(), cloud), 0);
  expectSameAsPcl(cloud, readLidarPcd(path("c.pcd")));
}

TEST_F(PcdPclTest, WeReadAnOrganisedPclCloud) {
  const auto cloud = pclCloud(16, 9, 16);
  ASSERT_EQ(pcl::io::savePCDFileBinary(path("o.pcd").string(), cloud), 0);
  expectSameAsPcl(cloud, readLidarPcd(path("o.pcd")));
}

TEST_F(PcdPclTest, WeReadVelodyneRingAndTimeInEveryEncoding) {
  // A sweep-like cloud: repeated rings and slowly changing values give LZF long matches and literals.
  pcl::PointCloud<rivermap_test::VelodynePoint> cloud;
  cloud.resize(20000);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    auto& p = cloud[i];
    p.x = static_cast<float>(i % 100) * 0.5f, p.y = -static_cast<float>(i / 100) * 0.25f, p.z = 0.0f;
    p.intensity = i % 7 == 0 ? 100.0f : 3.0f;
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.time = static_cast<float>(i / 16) * 1e-4f;
  }
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeBinaryCompressed(path("c.pcd").string(), cloud), 0);
  ASSERT_EQ(writer.writeBinary(path("b.pcd").string(), cloud), 0);
  ASSERT_EQ(writer.writeASCII(path("a.pcd").string(), cloud, 9), 0);
  for (const char* name : {"c.pcd", "b.pcd", "a.pcd"}) {
    const LidarCloud read = readLidarPcd(path(name));
    ASSERT_EQ(read.size(), cloud.size()) << name;
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < read.size(); ++i) {
      const auto& e = cloud[i];
      const auto& a = read[i];
      mismatches += e.x != a.x || e.y != a.y || e.z != a.z || e.intensity != a.intensity || e.ring != a.ring ||
                    e.time != a.t;
    }
    EXPECT_EQ(mismatches, 0u) << name;
  }
}

}  // namespace
}  // namespace rivermap::io
