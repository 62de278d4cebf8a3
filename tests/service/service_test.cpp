// rivermap-server as a separate process, over real DDS on loopback (deploy/dds/loopback.xml with a
// discovery tag of this test's own): malformed, unknown-boat and oversized uploads are answered REJECTED
// with the reason (or refused by the writer) and the server goes on answering; a boat fetches only the
// tiles it lacks, and after a map rebuild only the changed one; SIGTERM stops the server cleanly.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "client/link/shore_link.hpp"
#include "client/link/tile_cache.hpp"
#include "shared/core/child_process.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "tests/support/synthetic_map.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::service {
namespace {

using namespace std::chrono_literals;

const std::string kServer = std::string(RIVERMAP_BIN_DIR) + "/rivermap-server";
const std::string kProfile = std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/loopback.xml";

class ServiceFixture : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tag_ = std::string("rivermap-service-") + info->name() + "-" + std::to_string(::getpid());
    ::setenv("RIVERMAP_DDS_TAG", tag_.c_str(), 1);
  }
  std::unique_ptr<ChildProcess> startServer(const std::vector<std::string>& extra = {}, const std::string& log = "server.log") {
    std::vector<std::string> argv{kServer, path("map").string(), "--dds-profile", kProfile, "--workers", "1"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(argv, std::vector<std::pair<std::string, std::string>>{{"RIVERMAP_DDS_TAG", tag_}},
                                                path(log).string());
  }
  link::ShoreLinkConfig boat(const std::string& id) const {
    link::ShoreLinkConfig config;
    config.boat_id = id;
    config.dds_profile_xml = dds::loadProfile(kProfile);
    return config;
  }
  static bool waitForServer(link::ShoreLink& link, std::chrono::seconds timeout = 20s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      const double age = link.secondsSinceServerStatus();
      if (age >= 0.0 && age < 1.5) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }
  std::string tag_;
};

using service_server = ServiceFixture;  // suites are named service_*

std::vector<Eigen::Vector3d> wallScan() {
  std::vector<Eigen::Vector3d> points;
  for (double s = -20.0; s < 20.0; s += 0.2)
    for (double z = -0.3; z < 0.6; z += 0.2) points.emplace_back(s, 8.0, z);
  return points;
}

TEST_F(service_server, MalformedUnknownAndOversizedUploadsAreRejectedAndServingGoesOn) {
  test::writeSyntheticMap(path("map"));
  auto server = startServer({"--boats", "boat-1,boat-2"});
  link::ShoreLink link(boat("boat-1"));
  ASSERT_TRUE(waitForServer(link)) << "no server status within 20 s";

  // A raw writer, as a buggy or hostile client would have.
  dds::Participant raw(0, dds::loadProfile(kProfile));
  // Each upload in the partition of the boat it names (the server drops the others: see the security tests).
  const std::map<std::string, dds_entity_t> writers{
      {"boat-1", raw.createWriter(dds::Topic::kScanUpload, dds::boatPartition("boat-1"))},
      {"boat-2", raw.createWriter(dds::Topic::kScanUpload, dds::boatPartition("boat-2"))},
      {"boat-9", raw.createWriter(dds::Topic::kScanUpload, dds::boatPartition("boat-9"))}};
  const dds_entity_t reader = raw.createReader(dds::Topic::kCorrection, dds::kEveryBoatPartition);
  std::this_thread::sleep_for(1s);  // discovery of the new endpoints
  std::vector<int16_t> values(30, 200);
  auto upload = [&](const char* boat_id, std::uint32_t request_id) {
    rivermap_msg_ScanUpload u{};
    dds::copyBounded(u.boat_id, boat_id);
    u.request_id = request_id;
    u.scale_m = 0.005f;
    u.xyz_q._buffer = values.data();
    u.xyz_q._length = u.xyz_q._maximum = static_cast<uint32_t>(values.size());
    Eigen::Isometry3d prior = Eigen::Isometry3d::Identity();
    prior.translation() << 25.0, 25.0, 1.8;
    dds::toMessage(prior, dds::Matrix6d::Identity() * 0.01, u.prior);
    return u;
  };
  auto bad_length = upload("boat-1", 101);
  bad_length.xyz_q._length = 31;
  ASSERT_EQ(dds_write(writers.at("boat-1"), &bad_length), DDS_RETCODE_OK);
  auto bad_prior = upload("boat-2", 102);
  bad_prior.prior.pose.position_m[1] = NAN;
  ASSERT_EQ(dds_write(writers.at("boat-2"), &bad_prior), DDS_RETCODE_OK);
  auto stranger = upload("boat-9", 103);
  ASSERT_EQ(dds_write(writers.at("boat-9"), &stranger), DDS_RETCODE_OK);
  std::vector<int16_t> too_many(3 * (rivermap_msg_kMaxScanPoints + 1), 1);
  auto oversized = upload("boat-1", 104);
  oversized.xyz_q._buffer = too_many.data();
  oversized.xyz_q._length = oversized.xyz_q._maximum = static_cast<uint32_t>(too_many.size());
  EXPECT_NE(dds_write(writers.at("boat-1"), &oversized), DDS_RETCODE_OK);  // never leaves the boat

  std::map<std::uint32_t, std::pair<int, std::string>> answers;
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (answers.size() < 3 && std::chrono::steady_clock::now() < until) {
    void* samples[8] = {nullptr};
    dds_sample_info_t infos[8];
    const int n = dds_take(reader, samples, infos, 8, 8);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& c = *static_cast<const rivermap_msg_Correction*>(samples[i]);
      answers[c.request_id] = {c.status, c.reason};
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(answers.count(101), 1u);
  EXPECT_EQ(answers[101].first, rivermap_msg_CORRECTION_REJECTED);
  EXPECT_CONTAINS(answers[101].second, "xyz_q");
  ASSERT_EQ(answers.count(102), 1u);
  EXPECT_EQ(answers[102].first, rivermap_msg_CORRECTION_REJECTED);
  EXPECT_CONTAINS(answers[102].second, "prior.pose.position_m");
  ASSERT_EQ(answers.count(103), 1u);
  EXPECT_EQ(answers[103].first, rivermap_msg_CORRECTION_REJECTED);
  EXPECT_CONTAINS(answers[103].second, "unknown boat");
  EXPECT_EQ(answers.count(104), 0u);

  // The server still answers a well-formed upload of a known boat (with a relocalization verdict).
  ASSERT_TRUE(link.upload(7, 1000.0, Eigen::Isometry3d(Eigen::Translation3d(25.0, 25.0, 1.8)),
                          dds::Matrix6d::Identity() * 0.01, wallScan()));
  std::vector<link::ReceivedCorrection> got;  // boat-1 also hears the rejection of its malformed 101
  const auto until2 = std::chrono::steady_clock::now() + 20s;
  while (got.empty() && std::chrono::steady_clock::now() < until2) {
    for (auto& c : link.takeCorrections())
      if (c.request_id == 7) got.push_back(c);
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].request_id, 7u);
  EXPECT_NE(got[0].status, rivermap_msg_CORRECTION_REJECTED);
  EXPECT_DOUBLE_EQ(got[0].scan_stamp_s, 1000.0);
  EXPECT_TRUE(server->running());

  server->signal(SIGTERM);
  EXPECT_EQ(server->wait(10s), 0) << "rivermap-server did not stop cleanly on SIGTERM";
  EXPECT_CONTAINS(io::readFile(path("server.log")), "stopped: 1 answered");
}

// Drains chunks into the cache until `tiles` complete tile versions or an up-to-date reply arrived.
void receive(link::ShoreLink& link, link::TileCache& cache, std::size_t tiles, std::size_t up_to_date_replies) {
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < until) {
    link.takeChunks([&](const rivermap_msg_TileChunk& chunk) { cache.accept(chunk); });
    if (cache.stats().tiles_received >= tiles && cache.stats().up_to_date_replies >= up_to_date_replies) return;
    std::this_thread::sleep_for(20ms);
  }
}

TEST_F(service_server, ABoatFetchesOnlyTheTilesItLacksAndAfterARebuildOnlyTheChangedOne) {
  test::writeSyntheticMap(path("map"));
  auto server = startServer();
  link::ShoreLink link(boat("boat-1"));
  ASSERT_TRUE(waitForServer(link));
  std::this_thread::sleep_for(500ms);
  link::TileCache cache(path("boat_tiles"));

  // First request: the boat holds two of the six tiles already (as if from an earlier trip).
  std::map<map::TileId, std::uint32_t> held{{{0, 0}, 1}, {{1, 0}, 1}};
  ASSERT_TRUE(link.requestTiles(1, {75.0, 50.0}, 200.0, held));
  receive(link, cache, 4, 0);
  EXPECT_EQ(cache.stats().tiles_received, 4u);
  EXPECT_EQ(cache.held().count({0, 0}), 0u);  // not sent
  EXPECT_EQ(cache.held().count({2, 1}), 1u);
  EXPECT_EQ(cache.stats().rejected_files, 0u);

  // Everything held: an up-to-date reply, no chunks.
  held = cache.held();
  held[{0, 0}] = 1;
  held[{1, 0}] = 1;
  const std::size_t chunks_before = cache.stats().chunks_received;
  ASSERT_TRUE(link.requestTiles(2, {75.0, 50.0}, 200.0, held));
  receive(link, cache, 0, 1);
  EXPECT_EQ(cache.stats().up_to_date_replies, 1u);
  EXPECT_EQ(cache.stats().chunks_received, chunks_before);

  // The map is rebuilt with tile (2, 1) changed (version 2); the server restarts on it.
  server->signal(SIGTERM);
  ASSERT_EQ(server->wait(10s), 0);
  std::filesystem::remove_all(path("map"));
  test::writeSyntheticMap(
      path("map"), 3, 2, [](map::TileId id) { return id == map::TileId{2, 1} ? 1.5 : 0.0; },
      [](map::TileId id) { return id == map::TileId{2, 1} ? 2 : 1; });
  server = startServer();
  ASSERT_TRUE(waitForServer(link));
  std::this_thread::sleep_for(500ms);
  ASSERT_TRUE(link.requestTiles(3, {75.0, 50.0}, 200.0, held));
  receive(link, cache, 5, 1);
  EXPECT_EQ(cache.stats().tiles_received, 5u);  // only the changed tile came
  EXPECT_EQ(cache.held().at({2, 1}), 2u);
  // And the cache on disk survives a restart of the boat.
  link::TileCache reopened(path("boat_tiles"));
  EXPECT_EQ(reopened.held().size(), 4u);
  EXPECT_EQ(reopened.held().at({2, 1}), 2u);
}

// Two servers on the same map, each answering one region (x below / from 75 m); a boat sailing along x from
// 10 to 140 m uploads every 10 m and waits for each answer: every upload is answered exactly once, by the
// server of the region its prior lies in, with no gap at the border.
TEST_F(service_server, ABoatCrossingFromOneRegionToTheNextKeepsGettingCorrections) {
  test::writeSyntheticMap(path("map"));
  {  // the map's search structures stored, as rivermap-map build writes them: no tile is built on the request path
    ChildProcess index({std::string(RIVERMAP_BIN_DIR) + "/rivermap-map", "index", "-q", path("map").string()}, {}, path("index.log").string());
    ASSERT_EQ(index.wait(60s), 0) << io::readFile(path("index.log"));
  }
  auto west = startServer({"--region", "-1000:-1000:75:1000", "--max-upload-hz", "100", "--server-id", "west"}, "west.log");
  auto east = startServer({"--region", "75:-1000:1000:1000", "--max-upload-hz", "100", "--server-id", "east"}, "east.log");
  link::ShoreLink link(boat("boat-1"));
  ASSERT_TRUE(waitForServer(link));
  std::this_thread::sleep_for(1500ms);  // both servers' readers matched
  std::map<std::uint32_t, int> answers;  // request id -> answers received
  std::uint32_t request = 0;
  for (double x = 10.0; x <= 140.0; x += 10.0) {
    ++request;
    ASSERT_TRUE(link.upload(request, 1000.0 + x, Eigen::Isometry3d(Eigen::Translation3d(x, 25.0, 1.8)), dds::Matrix6d::Identity() * 0.01,
                            wallScan()));
    const auto until = std::chrono::steady_clock::now() + 20s;
    while (answers[request] == 0 && std::chrono::steady_clock::now() < until) {
      for (const auto& c : link.takeCorrections()) {
        EXPECT_NE(c.status, rivermap_msg_CORRECTION_REJECTED) << c.reason;
        EXPECT_NE(c.status, rivermap_msg_CORRECTION_BUSY);
        ++answers[c.request_id];
      }
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_EQ(answers[request], 1) << "upload at x = " << x << " m not answered";
  }
  std::this_thread::sleep_for(1s);  // a second answer to any of them would arrive by now
  for (const auto& c : link.takeCorrections()) ++answers[c.request_id];
  for (const auto& [id, count] : answers) EXPECT_EQ(count, 1) << "request " << id;
  west->signal(SIGTERM);
  east->signal(SIGTERM);
  ASSERT_EQ(west->wait(10s), 0);
  ASSERT_EQ(east->wait(10s), 0);
  // x = 10..70 (7 uploads) is the west's, 80..140 (7) the east's; each saw the other's 7 and left them.
  const std::string west_log = io::readFile(path("west.log")), east_log = io::readFile(path("east.log"));
  EXPECT_CONTAINS(west_log, "stopped: 7 answered");
  EXPECT_CONTAINS(east_log, "stopped: 7 answered");
  EXPECT_CONTAINS(west_log, "7 another region's");
  EXPECT_CONTAINS(east_log, "7 another region's");
  // Every tile either server loaded (the prefetcher's and the requests') was read, none built.
  EXPECT_CONTAINS(west_log, "stored search structures read, 0 built");
  EXPECT_CONTAINS(east_log, "stored search structures read, 0 built");
}

// An active server and a standby for it; a boat uploads every 200 ms. While the active one runs, the standby
// answers nothing; after the active one is killed (SIGKILL: no goodbye), the standby answers within 5 s
// (its timeout is 2 s; the gap is measured and printed), and every upload is answered at most once.
TEST_F(service_server, AStandbyTakesOverWithinFiveSecondsWhenTheActiveServerDies) {
  test::writeSyntheticMap(path("map"));
  auto active = startServer({"--server-id", "active", "--max-upload-hz", "100"}, "active.log");
  auto standby = startServer({"--server-id", "standby", "--standby-for", "active", "--standby-timeout", "2", "--max-upload-hz", "100"},
                             "standby.log");
  link::ShoreLink link(boat("boat-1"));
  ASSERT_TRUE(waitForServer(link));
  std::this_thread::sleep_for(1500ms);
  std::map<std::uint32_t, int> answers;
  std::uint32_t request = 0;
  auto sailFor = [&](std::chrono::milliseconds duration) {  // one upload every 200 ms, answers collected
    for (const auto until = std::chrono::steady_clock::now() + duration; std::chrono::steady_clock::now() < until;) {
      ASSERT_TRUE(link.upload(++request, 1000.0 + request, Eigen::Isometry3d(Eigen::Translation3d(25.0, 25.0, 1.8)),
                              dds::Matrix6d::Identity() * 0.01, wallScan()));
      const auto next = std::chrono::steady_clock::now() + 200ms;
      while (std::chrono::steady_clock::now() < next) {
        for (const auto& c : link.takeCorrections()) ++answers[c.request_id];
        std::this_thread::sleep_for(10ms);
      }
    }
  };
  sailFor(3s);
  const std::uint32_t last_before_kill = request;
  std::size_t answered_before = answers.size();
  EXPECT_GE(answered_before, 10u);
  active->signal(SIGKILL);
  const auto killed = std::chrono::steady_clock::now();
  active->wait(5s);
  // Sail on until an upload made after the kill is answered (by the standby), at most 10 s.
  double takeover_s = -1.0;
  for (const auto until = killed + 10s; takeover_s < 0.0 && std::chrono::steady_clock::now() < until;) {
    sailFor(200ms);
    for (const auto& [id, count] : answers)
      if (id > last_before_kill + 1 && count > 0) {
        takeover_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed).count();
        break;
      }
  }
  std::printf("standby took over %.2f s after the active server was killed\n", takeover_s);
  ASSERT_GT(takeover_s, 0.0) << "the standby never answered";
  EXPECT_LE(takeover_s, 5.0);
  sailFor(1s);
  for (const auto& [id, count] : answers) EXPECT_LE(count, 1) << "request " << id << " answered twice";
  standby->signal(SIGTERM);
  ASSERT_EQ(standby->wait(10s), 0);
  const std::string log = io::readFile(path("standby.log"));
  EXPECT_CONTAINS(log, "taking over from 'active'");
  EXPECT_CONTAINS(log, "1 takeovers");
}

TEST_F(service_server, AMissingMapFolderIsNamedAndTheServerExitsNonZero) {
  auto server = startServer();
  EXPECT_EQ(server->wait(10s), 1);
  EXPECT_CONTAINS(io::readFile(path("server.log")), "map.json");
  test::writeSyntheticMap(path("map"));
  for (const std::string& bad : {"1:2:3", "5:0:1:10", "a:0:1:1"}) {
    auto refused = startServer({"--region", bad}, "region.log");
    EXPECT_EQ(refused->wait(10s), 1) << bad;
    EXPECT_CONTAINS(io::readFile(path("region.log")), "--region '" + bad + "'");
  }
}

}  // namespace
}  // namespace rivermap::service
