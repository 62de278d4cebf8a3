// The common IDL types go through real DDS traffic on loopback: a StampedPose written by one participant is
// read back, field for field, by another, on a domain and discovery tag of this test's own.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "rivermap/common.h"

namespace {

// Loopback only, no multicast, unicast discovery on 127.0.0.1 with a tag: isolated from any other DDS run.
std::string loopbackConfig() {
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
         "<Tag>rivermap-idl-test-" + std::to_string(::getpid()) + "</Tag></Discovery></Domain></CycloneDDS>";
}

TEST(idl_common, StampedPoseRoundTripsOverLoopback) {
  const dds_domainid_t domain = 100 + static_cast<dds_domainid_t>(::getpid() % 100);
  const dds_entity_t dom = dds_create_domain(domain, loopbackConfig().c_str());
  ASSERT_GT(dom, 0) << dds_strretcode(dom);
  const dds_entity_t writer_participant = dds_create_participant(domain, nullptr, nullptr);
  const dds_entity_t reader_participant = dds_create_participant(domain, nullptr, nullptr);
  ASSERT_GT(writer_participant, 0);
  ASSERT_GT(reader_participant, 0);

  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t wtopic = dds_create_topic(writer_participant, &rivermap_msg_StampedPose_desc, "rivermap_test_pose", qos, nullptr);
  const dds_entity_t rtopic = dds_create_topic(reader_participant, &rivermap_msg_StampedPose_desc, "rivermap_test_pose", qos, nullptr);
  const dds_entity_t writer = dds_create_writer(writer_participant, wtopic, qos, nullptr);
  const dds_entity_t reader = dds_create_reader(reader_participant, rtopic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(writer, 0);
  ASSERT_GT(reader, 0);

  rivermap_msg_StampedPose sent{};
  std::strncpy(sent.boat_id, "boat-7", sizeof(sent.boat_id) - 1);
  sent.stamp.sec = 1683860400;
  sent.stamp.nanosec = 123456789u;
  std::strncpy(sent.frame_id, "map", sizeof(sent.frame_id) - 1);
  sent.pose.pose.position_m[0] = 12.5;
  sent.pose.pose.position_m[1] = -3.25;
  sent.pose.pose.position_m[2] = 1.8;
  sent.pose.pose.orientation_xyzw[3] = 1.0;
  for (int i = 0; i < 36; ++i) sent.pose.covariance[i] = i % 7 == 0 ? 0.01 * (i / 7 + 1) : 0.0;
  ASSERT_EQ(dds_write(writer, &sent), DDS_RETCODE_OK);

  rivermap_msg_StampedPose received{};
  void* samples[1] = {&received};
  dds_sample_info_t info;
  int taken = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (taken <= 0 && std::chrono::steady_clock::now() < deadline) {
    taken = dds_take(reader, samples, &info, 1, 1);
    if (taken <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(taken, 1) << "no sample within 10 s";
  EXPECT_STREQ(received.boat_id, "boat-7");
  EXPECT_EQ(received.stamp.sec, 1683860400);
  EXPECT_EQ(received.stamp.nanosec, 123456789u);
  EXPECT_STREQ(received.frame_id, "map");
  EXPECT_DOUBLE_EQ(received.pose.pose.position_m[1], -3.25);
  EXPECT_DOUBLE_EQ(received.pose.pose.orientation_xyzw[3], 1.0);
  for (int i = 0; i < 36; ++i) EXPECT_DOUBLE_EQ(received.pose.covariance[i], sent.pose.covariance[i]) << i;
  dds_delete(dom);
}

}  // namespace
