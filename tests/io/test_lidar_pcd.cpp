// Our PCD reader and writer on their own: exact round trips, the header variants other tools write, and the
// errors for malformed files. Compatibility with PCL itself is in test_lidar_pcd_pcl.cpp.
#include "shared/io/lidar_pcd.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::io {
namespace {

using test::errorOf;

using PcdTest = test::TempDirTest;

LidarCloud randomCloud(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> metres(-120.0f, 120.0f), unit(0.0f, 1.0f);
  LidarCloud cloud(n);
  for (auto& p : cloud) {
    p.x = metres(rng), p.y = metres(rng), p.z = metres(rng) / 10.0f;
    p.intensity = 255.0f * unit(rng);
    p.ring = static_cast<std::uint16_t>(rng() % 128);
    p.t = 0.1f * unit(rng);
  }
  return cloud;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectSamePoints(const LidarCloud& expected, const LidarCloud& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto &e = expected[i], &a = actual[i];
    EXPECT_TRUE(sameBits(e.x, a.x) && sameBits(e.y, a.y) && sameBits(e.z, a.z)) << "point " << i;
    EXPECT_TRUE(sameBits(e.intensity, a.intensity)) << "point " << i;
    EXPECT_EQ(e.ring, a.ring) << "point " << i;
    EXPECT_TRUE(sameBits(e.t, a.t)) << "point " << i;
  }
}

/// The InputError message `action` throws, or a marker when it throws none.


/// A PCD header over FIELDS/SIZE/TYPE/COUNT lines given whole, for hand-made files.
std::string header(const std::string& fields, const std::string& sizes, const std::string& types,
                   const std::string& counts, std::size_t points, const std::string& data) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types + "\nCOUNT " + counts +
         "\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

template <class T>
void append(std::string& bytes, T value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

TEST_F(PcdTest, RoundTripIsBitExact) {
  const LidarCloud cloud = randomCloud(5000, 1);
  writeLidarPcd(path("sweep.pcd"), cloud);
  expectSamePoints(cloud, readLidarPcd(path("sweep.pcd")));
}

TEST_F(PcdTest, ExtremeValuesAndNanPointsAreKeptAsRead) {
  LidarCloud cloud(4);
  cloud[0].x = std::numeric_limits<float>::quiet_NaN();
  cloud[1].y = std::numeric_limits<float>::infinity();
  cloud[2].z = -std::numeric_limits<float>::max();
  cloud[2].ring = 65535;
  cloud[3].t = std::numeric_limits<float>::denorm_min();
  writeLidarPcd(path("nan.pcd"), cloud);
  const LidarCloud read = readLidarPcd(path("nan.pcd"));
  expectSamePoints(cloud, read);
  EXPECT_TRUE(std::isnan(read[0].x));
}

TEST_F(PcdTest, EmptyCloudRoundTrips) {
  writeLidarPcd(path("empty.pcd"), {});
  LidarCloud read = randomCloud(3, 2);
  readLidarPcd(path("empty.pcd"), read);
  EXPECT_TRUE(read.empty());
}

TEST_F(PcdTest, HeaderIsBinaryPcd07WithTheDocumentedFields) {
  writeLidarPcd(path("sweep.pcd"), randomCloud(3, 3));
  const std::string file = readFile(path("sweep.pcd"));
  const std::string expected = header("x y z intensity ring t", "4 4 4 4 2 4", "F F F F U F", "1 1 1 1 1 1", 3, "binary");
  const std::size_t version_at = file.find("VERSION"), data_at = file.find("DATA binary\n") + 12;
  ASSERT_NE(version_at, std::string::npos);
  EXPECT_EQ(file.substr(version_at, data_at - version_at), expected.substr(expected.find("VERSION")));
  EXPECT_EQ(file.size(), data_at + 3 * 22);  // packed 22-byte records
}

TEST_F(PcdTest, WriteIsAtomicAndOverwrites) {
  writeLidarPcd(path("sweep.pcd"), randomCloud(10, 4));
  const LidarCloud second = randomCloud(7, 5);
  writeLidarPcd(path("sweep.pcd"), second);
  expectSamePoints(second, readLidarPcd(path("sweep.pcd")));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(path(""))) ++files;
  EXPECT_EQ(files, 1u) << "a temporary file was left behind";
}

TEST_F(PcdTest, ReadingIntoACloudReusesItsCapacity) {
  LidarCloud cloud;
  writeLidarPcd(path("big.pcd"), randomCloud(1000, 6));
  writeLidarPcd(path("small.pcd"), randomCloud(10, 7));
  readLidarPcd(path("big.pcd"), cloud);
  const auto* storage = cloud.data();
  readLidarPcd(path("small.pcd"), cloud);
  EXPECT_EQ(cloud.size(), 10u);
  EXPECT_EQ(cloud.data(), storage);
  expectSamePoints(randomCloud(10, 7), cloud);
}

TEST_F(PcdTest, XyzCloudReadsBackWithZeroAttributes) {
  const std::vector<Eigen::Vector3f> points = {{1.5f, -2.25f, 3.0f}, {1e6f, -1e-6f, 0.0f}};
  writeXyzPcd(path("tile.pcd"), points);
  const LidarCloud read = readLidarPcd(path("tile.pcd"));
  ASSERT_EQ(read.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(Eigen::Vector3f(read[i].x, read[i].y, read[i].z), points[i]);
    EXPECT_EQ(read[i].intensity, 0.0f);
    EXPECT_EQ(read[i].ring, 0);
    EXPECT_EQ(read[i].t, 0.0f);
  }
}

TEST_F(PcdTest, AsciiWithAnyFieldOrderExtraFieldsAndCounts) {
  const auto file = writeText(
      "ascii.pcd", header("time normal ring x y z intensity rgb", "4 4 2 4 4 4 4 4", "F F U F F F F U",
                          "1 3 1 1 1 1 1 1", 2, "ascii") +
                       "0.05 0 0 1 7 1.5 -2 3 10 4278190080\n"
                       "\n"
                       "0.075 0.1 0.2 0.3 15 nan 1e3 -0.5 20.25 0\n");
  const LidarCloud read = readLidarPcd(file);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].x, 1.5f);
  EXPECT_EQ(read[0].y, -2.0f);
  EXPECT_EQ(read[0].z, 3.0f);
  EXPECT_EQ(read[0].intensity, 10.0f);
  EXPECT_EQ(read[0].ring, 7);
  EXPECT_EQ(read[0].t, 0.05f);
  EXPECT_TRUE(std::isnan(read[1].x));
  EXPECT_EQ(read[1].y, 1000.0f);
  EXPECT_EQ(read[1].ring, 15);
  EXPECT_EQ(read[1].intensity, 20.25f);
}

TEST_F(PcdTest, Version06HeaderWithoutCountPointsAndViewpoint) {
  const auto file = writeText("v06.pcd",
                              "VERSION .6\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n");
  const LidarCloud read = readLidarPcd(file);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].z, 3.0f);
}

TEST_F(PcdTest, BinaryWithEveryTypeAndSize) {
  // z y x as F8 I2 U1, padding, intensity U2, ring as a float, timestamp F8; organised 2 x 1.
  std::string bytes = header("z _ y x intensity ring timestamp", "8 1 2 1 2 4 8", "F U I U U F F", "1 3 1 1 1 1 1",
                             2, "binary");
  bytes.replace(bytes.find("WIDTH 2\nHEIGHT 1"), 16, "WIDTH 1\nHEIGHT 2");
  for (int i = 0; i < 2; ++i) {
    append(bytes, -1.25 * (i + 1));
    bytes.append(3, '\xff');
    append(bytes, static_cast<std::int16_t>(-300 + i));
    append(bytes, static_cast<std::uint8_t>(200 + i));
    append(bytes, static_cast<std::uint16_t>(60000));
    append(bytes, 31.0f + static_cast<float>(i));
    append(bytes, 0.025 * i);
  }
  const LidarCloud read = readLidarPcd(writeText("types.pcd", bytes));
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[1].x, 201.0f);
  EXPECT_EQ(read[1].y, -299.0f);
  EXPECT_EQ(read[1].z, -2.5f);
  EXPECT_EQ(read[1].intensity, 60000.0f);
  EXPECT_EQ(read[1].ring, 32);
  EXPECT_EQ(read[1].t, 0.025f);
  EXPECT_EQ(read[0].t, 0.0f);
}

TEST_F(PcdTest, IntegerTimeIsNanoseconds) {
  std::string bytes = header("x y z t", "4 4 4 4", "F F F U", "1 1 1 1", 1, "binary");
  append(bytes, 1.0f), append(bytes, 2.0f), append(bytes, 3.0f), append(bytes, std::uint32_t{50'000'000});
  EXPECT_FLOAT_EQ(readLidarPcd(writeText("ouster.pcd", bytes))[0].t, 0.05f);
}

TEST_F(PcdTest, BinaryCompressedWithOverlappingLongMatch) {
  // 4 points of x y z, all 1.0f: a 4-byte literal, then one 44-byte match at distance 4 (extended length).
  std::string bytes = header("x y z", "4 4 4", "F F F", "1 1 1", 4, "binary_compressed");
  const std::string lzf = std::string("\x03\x00\x00\x80\x3f", 5) + "\xe0\x23\x03";
  append(bytes, static_cast<std::uint32_t>(lzf.size())), append(bytes, std::uint32_t{48});
  bytes += lzf;
  const LidarCloud read = readLidarPcd(writeText("lzf.pcd", bytes));
  ASSERT_EQ(read.size(), 4u);
  for (const auto& p : read) EXPECT_EQ(Eigen::Vector3f(p.x, p.y, p.z), Eigen::Vector3f(1, 1, 1));
}

// ------------------------------------------------------------------------------------------- errors

class PcdErrorTest : public PcdTest {
 protected:
  /// Our file for a 3-point cloud with `from` replaced by `to` in its text.
  std::filesystem::path edited(const std::string& from, const std::string& to) {
    writeLidarPcd(path("good.pcd"), randomCloud(3, 8));
    std::string file = readFile(path("good.pcd"));
    const auto at = file.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) file.replace(at, from.size(), to);
    return writeText("bad.pcd", file);
  }
  std::string readError(const std::filesystem::path& file) {
    return errorOf([&] { readLidarPcd(file); });
  }
};

TEST_F(PcdErrorTest, TruncatedBinaryData) {
  writeLidarPcd(path("good.pcd"), randomCloud(3, 8));
  const std::string file = readFile(path("good.pcd"));
  const std::string message = readError(writeText("cut.pcd", file.substr(0, file.size() - 10)));
  EXPECT_CONTAINS(message, path("cut.pcd").string());
  EXPECT_CONTAINS(message, "expected 66 bytes of point data, file has 56");
}

TEST_F(PcdErrorTest, AHeaderClaimingMorePointsThanItsDataIsRefusedBeforeAllocating) {
  // Found by fuzz_pcd: WIDTH 309865383 over two bytes of ascii data took seconds (and gigabytes) to refuse.
  const std::string text = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                           "WIDTH 309865383\nHEIGHT 1\nPOINTS 309865383\nDATA ascii\n0\n";
  const std::string message = readError(writeText("huge.pcd", text));
  EXPECT_CONTAINS(message, "huge.pcd: field POINTS: 309865383 points");
  EXPECT_CONTAINS(message, "hold at most 1");
}

TEST_F(PcdErrorTest, NonNumericHeaderValue) {
  const std::string message = readError(edited("WIDTH 3", "WIDTH three"));
  EXPECT_CONTAINS(message, path("bad.pcd").string());
  EXPECT_CONTAINS(message, "WIDTH");
  EXPECT_CONTAINS(message, "three");
}

TEST_F(PcdErrorTest, MissingX) {
  const std::string message = readError(edited("FIELDS x y", "FIELDS u y"));
  EXPECT_CONTAINS(message, path("bad.pcd").string());
  EXPECT_CONTAINS(message, "FIELDS");
  EXPECT_CONTAINS(message, "'x'");
}

TEST_F(PcdErrorTest, MissingFields) {
  const std::string message = readError(edited("FIELDS x y z intensity ring t\n", ""));
  EXPECT_CONTAINS(message, "FIELDS: missing");
}

TEST_F(PcdErrorTest, SizeTypeCountLengthsMustMatchFields) {
  EXPECT_CONTAINS(readError(edited("SIZE 4 4 4 4 2 4", "SIZE 4 4 4 4 2")), "SIZE: 5 values for 6 FIELDS");
  EXPECT_CONTAINS(readError(edited("TYPE F F F F U F", "TYPE F F F F U F F")), "TYPE: 7 values for 6 FIELDS");
  EXPECT_CONTAINS(readError(edited("COUNT 1 1 1 1 1 1", "COUNT 1")), "COUNT: 1 values for 6 FIELDS");
  EXPECT_CONTAINS(readError(edited("COUNT 1 1 1 1 1 1", "COUNT 1 1 1 0 1 1")), "COUNT");
}

TEST_F(PcdErrorTest, UnsupportedTypes) {
  EXPECT_CONTAINS(readError(edited("SIZE 4 4 4 4 2 4", "SIZE 2 4 4 4 2 4")), "field 'x' has TYPE F with unsupported SIZE 2");
  EXPECT_CONTAINS(readError(edited("TYPE F F F F U F", "TYPE F F F F X F")), "unknown TYPE 'X'");
}

TEST_F(PcdErrorTest, PointsMustBeWidthTimesHeight) {
  const std::string message = readError(edited("POINTS 3", "POINTS 4"));
  EXPECT_CONTAINS(message, path("bad.pcd").string());
  EXPECT_CONTAINS(message, "POINTS: 4 != WIDTH * HEIGHT = 3 * 1");
}

TEST_F(PcdErrorTest, UnknownDataKindAndVersion) {
  EXPECT_CONTAINS(readError(edited("DATA binary", "DATA zip")), "DATA: 'zip'");
  EXPECT_CONTAINS(readError(edited("VERSION 0.7", "VERSION 0.5")), "VERSION");
}

TEST_F(PcdErrorTest, GarbageAndMissingFile) {
  std::string garbage(4096, '\0');
  std::mt19937 rng(9);
  for (auto& c : garbage) c = static_cast<char>(rng());
  const std::string message = readError(writeText("garbage.pcd", garbage));
  EXPECT_CONTAINS(message, path("garbage.pcd").string());
  EXPECT_CONTAINS(message, "not a PCD file");
  EXPECT_CONTAINS(readError(writeText("text.pcd", "hello\n")), "unknown keyword 'hello'");
  EXPECT_CONTAINS(readError(writeText("nodata.pcd", "VERSION 0.7\nFIELDS x y z\n")), "DATA: missing");
  EXPECT_CONTAINS(readError(writeText("zero.pcd", "")), "DATA: missing");
  EXPECT_CONTAINS(readError(path("absent.pcd")), "absent.pcd: cannot open");
}

TEST_F(PcdErrorTest, AsciiErrorsNameThePoint) {
  const std::string head = header("x y z", "4 4 4", "F F F", "1 1 1", 2, "ascii");
  const std::string bad_number = readError(writeText("a.pcd", head + "1 2 3\n4 five 6\n"));
  EXPECT_CONTAINS(bad_number, path("a.pcd").string());
  EXPECT_CONTAINS(bad_number, "point 1: field y: 'five' is not a number");
  EXPECT_CONTAINS(readError(writeText("b.pcd", head + "1 2 3\n4 5\n")), "point 1: expected 3 values, line has 2");
  EXPECT_CONTAINS(readError(writeText("c.pcd", head + "1 2 3\n")), "expected 2 points of ascii data, file has 1");
}

TEST_F(PcdErrorTest, CorruptCompressedData) {
  const std::string head = header("x y z", "4 4 4", "F F F", "1 1 1", 4, "binary_compressed");
  const auto file = [&](const std::string& name, std::uint32_t compressed, std::uint32_t plain, const std::string& lzf) {
    std::string bytes = head;
    append(bytes, compressed), append(bytes, plain);
    return writeText(name, bytes + lzf);
  };
  const std::string good = std::string("\x03\x00\x00\x80\x3f", 5) + "\xe0\x23\x03";
  EXPECT_CONTAINS(readError(file("a.pcd", 8, 40, good)), "uncompressed size 40 != POINTS * point size = 48");
  EXPECT_CONTAINS(readError(file("b.pcd", 20, 48, good)), "expected 20 bytes of compressed point data, file has 8");
  EXPECT_CONTAINS(readError(file("c.pcd", 3, 48, std::string("\x20\x05\x00", 3))), "back reference before the start");
  EXPECT_CONTAINS(readError(file("d.pcd", 5, 48, good.substr(0, 5))), "decompressed to 4 bytes, header says 48");
  EXPECT_CONTAINS(readError(file("e.pcd", 4, 48, good.substr(0, 4))), "literal run past the end");
  const std::string short_sizes = readError(writeText("f.pcd", head + "abc"));
  EXPECT_CONTAINS(short_sizes, path("f.pcd").string());
  EXPECT_CONTAINS(short_sizes, "expected 8 bytes of compressed data sizes, file has 3");
}

}  // namespace
}  // namespace rivermap::io
