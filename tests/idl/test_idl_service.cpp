// The service's IDL types through Cyclone DDS (a loopback domain and discovery tag of this test's own; both
// participants live in this process, so samples go through serialization and the bounds checks but not
// through the network; the service tests run separate processes): a quantized scan upload and a 256 KiB tile chunk arrive intact, a sample beyond a sequence bound is refused
// by the writer and never reaches a reader, and the transient-local catalog reaches a reader that joins late.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"
#include "tests/support/dds_loopback.hpp"

namespace {

using rivermap::test::LoopbackDomain;
using rivermap::test::takeOne;

struct Endpoints {
  dds_entity_t writer = 0, reader = 0;
};

Endpoints makeEndpoints(const LoopbackDomain& domain, const dds_topic_descriptor_t* type, const char* topic_name,
                        bool transient_local = false, bool create_reader = true) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 4);
  if (transient_local) dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  Endpoints e;
  const dds_entity_t writer_participant = domain.participant();
  const dds_entity_t topic = dds_create_topic(writer_participant, type, topic_name, qos, nullptr);
  e.writer = dds_create_writer(writer_participant, topic, qos, nullptr);
  if (create_reader) {
    const dds_entity_t reader_participant = domain.participant();
    const dds_entity_t reader_topic = dds_create_topic(reader_participant, type, topic_name, qos, nullptr);
    e.reader = dds_create_reader(reader_participant, reader_topic, qos, nullptr);
  }
  dds_delete_qos(qos);
  return e;
}

// Waits until the writer sees the reader, so that a volatile sample is not written into the void.
void waitForMatch(dds_entity_t writer) {
  for (int i = 0; i < 500; ++i) {
    dds_publication_matched_status_t status;
    if (dds_get_publication_matched_status(writer, &status) == DDS_RETCODE_OK && status.current_count > 0) return;
    dds_sleepfor(DDS_MSECS(10));
  }
}

TEST(idl_service, ScanUploadOfTwentyThousandPointsArrivesIntact) {
  LoopbackDomain domain("idl-scan");
  ASSERT_TRUE(domain.ok());
  const Endpoints e = makeEndpoints(domain, &rivermap_msg_ScanUpload_desc, "rivermap_test_scan");
  ASSERT_GT(e.writer, 0);
  ASSERT_GT(e.reader, 0);
  waitForMatch(e.writer);

  std::vector<int16_t> xyz_q(3 * 20000);
  for (std::size_t i = 0; i < xyz_q.size(); ++i) xyz_q[i] = static_cast<int16_t>((i * 7919) % 65536 - 32768);
  rivermap_msg_ScanUpload sent{};
  std::strncpy(sent.boat_id, "boat-3", sizeof(sent.boat_id) - 1);
  sent.request_id = 41;
  sent.scan_stamp.sec = 1693353600;
  sent.scale_m = 0.005f;
  sent.prior.pose.orientation_xyzw[3] = 1.0;
  sent.prior.covariance[0] = 4.0;
  sent.xyz_q._buffer = xyz_q.data();
  sent.xyz_q._length = sent.xyz_q._maximum = static_cast<uint32_t>(xyz_q.size());
  ASSERT_EQ(dds_write(e.writer, &sent), DDS_RETCODE_OK);

  rivermap_msg_ScanUpload received{};
  ASSERT_EQ(takeOne(e.reader, received), 1) << "no upload within 10 s";
  EXPECT_STREQ(received.boat_id, "boat-3");
  EXPECT_EQ(received.request_id, 41u);
  EXPECT_FLOAT_EQ(received.scale_m, 0.005f);
  EXPECT_DOUBLE_EQ(received.prior.covariance[0], 4.0);
  ASSERT_EQ(received.xyz_q._length, xyz_q.size());
  EXPECT_EQ(std::memcmp(received.xyz_q._buffer, xyz_q.data(), xyz_q.size() * sizeof(int16_t)), 0);
  dds_sample_free(&received, &rivermap_msg_ScanUpload_desc, DDS_FREE_CONTENTS);
}

TEST(idl_service, UploadBeyondTheSequenceBoundIsRefusedByTheWriter) {
  LoopbackDomain domain("idl-oversized");
  ASSERT_TRUE(domain.ok());
  const Endpoints e = makeEndpoints(domain, &rivermap_msg_ScanUpload_desc, "rivermap_test_scan_oversized");
  ASSERT_GT(e.reader, 0);
  waitForMatch(e.writer);

  std::vector<int16_t> too_many(3 * (rivermap_msg_kMaxScanPoints + 1), 1);
  rivermap_msg_ScanUpload sample{};
  std::strncpy(sample.boat_id, "boat-9", sizeof(sample.boat_id) - 1);
  sample.request_id = 1;
  sample.xyz_q._buffer = too_many.data();
  sample.xyz_q._length = sample.xyz_q._maximum = static_cast<uint32_t>(too_many.size());
  EXPECT_NE(dds_write(e.writer, &sample), DDS_RETCODE_OK);

  // The link still works: a bounded sample written next is the one that arrives.
  sample.request_id = 2;
  sample.xyz_q._length = 3;
  ASSERT_EQ(dds_write(e.writer, &sample), DDS_RETCODE_OK);
  rivermap_msg_ScanUpload received{};
  ASSERT_EQ(takeOne(e.reader, received), 1);
  EXPECT_EQ(received.request_id, 2u);
  EXPECT_EQ(received.xyz_q._length, 3u);
  dds_sample_free(&received, &rivermap_msg_ScanUpload_desc, DDS_FREE_CONTENTS);
}

TEST(idl_service, TileChunkOfTheMaximumSizeArrivesIntact) {
  LoopbackDomain domain("idl-chunk");
  ASSERT_TRUE(domain.ok());
  const Endpoints e = makeEndpoints(domain, &rivermap_msg_TileChunk_desc, "rivermap_test_chunk");
  ASSERT_GT(e.reader, 0);
  waitForMatch(e.writer);

  std::vector<uint8_t> bytes(rivermap_msg_kMaxChunkBytes);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(i * 31 + 7);
  rivermap_msg_TileChunk sent{};
  std::strncpy(sent.boat_id, "boat-1", sizeof(sent.boat_id) - 1);
  sent.tile.ix = -3;
  sent.tile.iy = 12;
  sent.tile.version = 5;
  sent.file = rivermap_msg_TILE_OCTOMAP;
  sent.chunk_index = 2;
  sent.chunk_count = 3;
  sent.total_bytes = 3 * rivermap_msg_kMaxChunkBytes;
  std::strncpy(sent.sha256, std::string(64, 'a').c_str(), sizeof(sent.sha256) - 1);
  sent.data._buffer = bytes.data();
  sent.data._length = sent.data._maximum = static_cast<uint32_t>(bytes.size());
  ASSERT_EQ(dds_write(e.writer, &sent), DDS_RETCODE_OK);

  rivermap_msg_TileChunk received{};
  ASSERT_EQ(takeOne(e.reader, received), 1);
  EXPECT_EQ(received.tile.ix, -3);
  EXPECT_EQ(received.tile.iy, 12);
  EXPECT_EQ(received.file, rivermap_msg_TILE_OCTOMAP);
  EXPECT_EQ(received.chunk_index, 2u);
  ASSERT_EQ(received.data._length, bytes.size());
  EXPECT_EQ(std::memcmp(received.data._buffer, bytes.data(), bytes.size()), 0);
  dds_sample_free(&received, &rivermap_msg_TileChunk_desc, DDS_FREE_CONTENTS);
}

TEST(idl_service, TransientLocalCatalogReachesAReaderThatJoinsLate) {
  LoopbackDomain domain("idl-catalog");
  ASSERT_TRUE(domain.ok());
  const Endpoints e = makeEndpoints(domain, &rivermap_msg_TileCatalog_desc, "rivermap_test_catalog",
                                    /*transient_local=*/true, /*create_reader=*/false);
  ASSERT_GT(e.writer, 0);
  std::vector<rivermap_msg_CatalogTile> tiles(2);
  tiles[0].tile = {0, 0, 1};
  tiles[0].point_count = 1000;
  tiles[1].tile = {1, 0, 4};
  tiles[1].point_count = 2500;
  rivermap_msg_TileCatalog catalog{};
  std::strncpy(catalog.map_id, "river", sizeof(catalog.map_id) - 1);
  catalog.map_version = 7;
  catalog.tile_size_m = 50.0;
  catalog.tiles._buffer = tiles.data();
  catalog.tiles._length = catalog.tiles._maximum = 2;
  ASSERT_EQ(dds_write(e.writer, &catalog), DDS_RETCODE_OK);

  // Only now does the console (or a boat) start.
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 4);
  const dds_entity_t participant = domain.participant();
  const dds_entity_t topic = dds_create_topic(participant, &rivermap_msg_TileCatalog_desc, "rivermap_test_catalog", qos, nullptr);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);
  rivermap_msg_TileCatalog received{};
  ASSERT_EQ(takeOne(reader, received), 1) << "the late reader did not get the catalog";
  EXPECT_EQ(received.map_version, 7u);
  ASSERT_EQ(received.tiles._length, 2u);
  EXPECT_EQ(received.tiles._buffer[1].tile.version, 4u);
  EXPECT_EQ(received.tiles._buffer[1].point_count, 2500u);
  dds_sample_free(&received, &rivermap_msg_TileCatalog_desc, DDS_FREE_CONTENTS);
}

}  // namespace
