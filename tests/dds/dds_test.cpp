// The service's DDS layer: profile expansion and the two deploy/ profiles, the topic table's QoS, the scan
// encoding's precision, and the checks that turn a malformed upload into a named reason.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "shared/core/input_error.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/scan_codec.hpp"
#include "tests/support/dds_loopback.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::dds {
namespace {

const std::string kProfiles = std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/";

TEST(dds_profile, ExpandsVariablesAndDefaults) {
  ::setenv("RIVERMAP_TEST_VAR", "tag-42", 1);
  ::unsetenv("RIVERMAP_TEST_UNSET");
  EXPECT_EQ(expandEnvironment("<Tag>${RIVERMAP_TEST_VAR}</Tag>", "x"), "<Tag>tag-42</Tag>");
  EXPECT_EQ(expandEnvironment("${RIVERMAP_TEST_VAR:-other}", "x"), "tag-42");
  EXPECT_EQ(expandEnvironment("a${RIVERMAP_TEST_UNSET:-fallback}b", "x"), "afallbackb");
  EXPECT_EQ(expandEnvironment("no references $ here", "x"), "no references $ here");
}

TEST(dds_profile, UnsetVariableWithoutDefaultIsNamed) {
  ::unsetenv("RIVERMAP_TEST_UNSET");
  const std::string error = test::errorOf([] { expandEnvironment("<Tag>${RIVERMAP_TEST_UNSET}</Tag>", "p.xml"); });
  EXPECT_CONTAINS(error, "p.xml");
  EXPECT_CONTAINS(error, "RIVERMAP_TEST_UNSET");
  EXPECT_CONTAINS(test::errorOf([] { expandEnvironment("${OPEN", "p.xml"); }), "unclosed");
}

TEST(dds_profile, MissingOrForeignFileIsNamed) {
  EXPECT_CONTAINS(test::errorOf([] { loadProfile("/nonexistent/profile.xml"); }), "/nonexistent/profile.xml");
  const std::string foreign = ::testing::TempDir() + "/rivermap-foreign-" + std::to_string(::getpid()) + ".xml";
  { std::ofstream(foreign) << "<fastdds><profiles/></fastdds>\n"; }
  EXPECT_CONTAINS(test::errorOf([&] { loadProfile(foreign); }), "not a Cyclone DDS configuration");
  std::remove(foreign.c_str());
}

// The field profile is secure: tests/security starts a participant from it with an identity.
TEST(dds_profile, TheLoopbackProfileStartsAParticipant) {
  ::setenv("RIVERMAP_DDS_TAG", ("rivermap-dds-test-" + std::to_string(::getpid())).c_str(), 1);
  Participant loopback(110 + ::getpid() % 50, loadProfile(kProfiles + "loopback.xml"));
  EXPECT_GT(loopback.handle(), 0);
  EXPECT_FALSE(loopback.secure());
}

TEST(dds_topics, TableGivesTheDocumentedQos) {
  const TopicSpec& catalog = topicSpec(Topic::kTileCatalog);
  EXPECT_STREQ(catalog.name, "rivermap/tile_catalog");
  EXPECT_TRUE(catalog.transient_local);
  dds_qos_t* qos = createQos(catalog);
  dds_durability_kind_t durability;
  ASSERT_TRUE(dds_qget_durability(qos, &durability));
  EXPECT_EQ(durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_delete_qos(qos);
  EXPECT_FALSE(topicSpec(Topic::kBoatStatus).reliable);
  EXPECT_EQ(topicSpec(Topic::kTileChunk).keep_last, 0);
}

TEST(dds_topics, CorrectionTravelsBetweenTwoParticipantsOfTheTable) {
  test::LoopbackDomain domain("dds-topics");
  ASSERT_TRUE(domain.ok());
  Participant server(domain.id(), "");
  Participant boat(domain.id(), "");
  const dds_entity_t writer = server.createWriter(Topic::kCorrection, boatPartition("boat-2"));
  const dds_entity_t reader = boat.createReader(Topic::kCorrection, boatPartition("boat-2"));
  for (int i = 0; i < 500; ++i) {
    dds_publication_matched_status_t status;
    dds_get_publication_matched_status(writer, &status);
    if (status.current_count > 0) break;
    dds_sleepfor(DDS_MSECS(10));
  }
  rivermap_msg_Correction sent{};
  copyBounded(sent.boat_id, "boat-2");
  sent.request_id = 9;
  sent.status = rivermap_msg_CORRECTION_DEGENERATE;
  sent.degenerate_axes[0] = true;
  copyBounded(sent.reason, "x unobservable along a monotonous revetment");
  sent.scan_stamp = toStamp(1693353600.25);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << 10.0, -2.0, 1.8;
  toMessage(T, Matrix6d::Identity() * 0.01, sent.pose);
  ASSERT_EQ(dds_write(writer, &sent), DDS_RETCODE_OK);
  rivermap_msg_Correction received{};
  ASSERT_EQ(test::takeOne(reader, received), 1);
  EXPECT_EQ(received.status, rivermap_msg_CORRECTION_DEGENERATE);
  EXPECT_TRUE(received.degenerate_axes[0]);
  EXPECT_FALSE(received.degenerate_axes[1]);
  EXPECT_STREQ(received.reason, "x unobservable along a monotonous revetment");
  EXPECT_DOUBLE_EQ(toSeconds(received.scan_stamp), 1693353600.25);
  EXPECT_NEAR((toIsometry(received.pose.pose).translation() - T.translation()).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(toCovariance(received.pose)(5, 5), 0.01);
}

TEST(dds_messages, StampRoundsIntoTheNextSecond) {
  const rivermap_msg_Stamp stamp = toStamp(10.9999999999);
  EXPECT_EQ(stamp.sec, 11);
  EXPECT_EQ(stamp.nanosec, 0u);
}

TEST(dds_scan_codec, QuantizationErrorIsBelowHalfTheScale) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1000; ++i) points.emplace_back(0.137 * i - 60.0, 100.0 - 0.211 * i, 0.0031 * i - 1.5);
  std::vector<int16_t> xyz_q;
  EXPECT_EQ(encodeScan(points, kDefaultScanScale_m, xyz_q), 0u);
  rivermap_msg_ScanUpload upload{};
  upload.scale_m = kDefaultScanScale_m;
  upload.xyz_q._buffer = xyz_q.data();
  upload.xyz_q._length = static_cast<uint32_t>(xyz_q.size());
  std::vector<Eigen::Vector3d> decoded;
  decodeScan(upload, decoded);
  ASSERT_EQ(decoded.size(), points.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) worst = std::max(worst, (decoded[i] - points[i]).cwiseAbs().maxCoeff());
  EXPECT_LE(worst, 0.5 * kDefaultScanScale_m + 1e-9);
  EXPECT_GT(worst, 0.1 * kDefaultScanScale_m);  // it is quantized, not passed through
}

TEST(dds_scan_codec, NonFiniteAndOutOfRangePointsAreLeftOut) {
  const std::vector<Eigen::Vector3d> points{{1, 2, 3}, {NAN, 0, 0}, {200.0, 0, 0}, {0, 0, INFINITY}, {-5, 4, 0.5}};
  std::vector<int16_t> xyz_q;
  EXPECT_EQ(encodeScan(points, kDefaultScanScale_m, xyz_q), 3u);
  EXPECT_EQ(xyz_q.size(), 6u);
}

class UploadValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    copyBounded(upload.boat_id, "boat-1");
    upload.scale_m = kDefaultScanScale_m;
    xyz_q.assign(30, 100);
    upload.xyz_q._buffer = xyz_q.data();
    upload.xyz_q._length = 30;
    toMessage(Eigen::Isometry3d::Identity(), Matrix6d::Identity(), upload.prior);
  }
  std::vector<int16_t> xyz_q;
  rivermap_msg_ScanUpload upload{};
};

using dds_upload_validation = UploadValidation;  // suites are named dds_*

TEST_F(dds_upload_validation, AWellFormedUploadPasses) { EXPECT_EQ(validateUpload(upload), ""); }

TEST_F(dds_upload_validation, EachMalformedFieldIsNamed) {
  auto reason = [this](auto&& spoil) {
    rivermap_msg_ScanUpload copy = upload;
    spoil(copy);
    return validateUpload(copy);
  };
  EXPECT_CONTAINS(reason([](auto& u) { u.boat_id[0] = '\0'; }), "boat_id");
  EXPECT_CONTAINS(reason([](auto& u) { u.scale_m = 0.0f; }), "scale_m");
  EXPECT_CONTAINS(reason([](auto& u) { u.scale_m = NAN; }), "scale_m");
  EXPECT_CONTAINS(reason([](auto& u) { u.xyz_q._length = 31; }), "multiple of 3");
  EXPECT_CONTAINS(reason([](auto& u) { u.xyz_q._length = 0; }), "empty");
  EXPECT_CONTAINS(reason([](auto& u) { u.prior.pose.position_m[1] = NAN; }), "prior.pose.position_m");
  EXPECT_CONTAINS(reason([](auto& u) { u.prior.pose.orientation_xyzw[3] = 2.0; }), "unit quaternion");
  EXPECT_CONTAINS(reason([](auto& u) { u.prior.covariance[14] = -1.0; }), "prior.covariance[14]");
  EXPECT_CONTAINS(reason([](auto& u) { u.prior.covariance[3] = INFINITY; }), "prior.covariance[3]");
  EXPECT_CONTAINS(reason([](auto& u) { u.scan_stamp.nanosec = 1000000000u; }), "nanosec");
}

}  // namespace
}  // namespace rivermap::dds
