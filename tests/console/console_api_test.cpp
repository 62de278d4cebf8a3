// rivermap-console as a separate process on loopback DDS (deploy/dds/loopback.xml, a discovery tag of this
// test's own): the test publishes what boats and a server would, and reads the console's HTTP API and WebSocket
// as a script or the page would. Also: the access token, the refusal to listen beyond loopback without one, and
// that the console's participant publishes nothing.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "rivermap/map_changes.h"
#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"
#include "server/service/map_change_message.hpp"
#include "shared/core/child_process.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "tests/support/console_process.hpp"
#include "tests/support/console_websocket.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::console {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

const std::string kConsole = std::string(RIVERMAP_BIN_DIR) + "/rivermap-console";
const std::string kProfile = std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/loopback.xml";

struct HttpResponse {
  int status = 0;
  std::string headers;
  std::string body;
};

// One HTTP/1.1 GET (or other method) over a plain socket, the connection closed after it.
HttpResponse request(unsigned short port, const std::string& target, const std::string& extra_headers = "",
                     const std::string& method = "GET") {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  HttpResponse response;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return response;
  }
  const std::string text = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra_headers + "\r\n";
  if (::send(fd, text.data(), text.size(), 0) < 0) ADD_FAILURE() << "send failed";
  std::string all;
  char buffer[65536];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) all.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  const std::size_t split = all.find("\r\n\r\n");
  if (split == std::string::npos || all.size() < 12) return response;
  response.status = std::stoi(all.substr(9, 3));
  response.headers = all.substr(0, split);
  response.body = all.substr(split + 4);
  return response;
}

template <std::size_t N>
void setString(char (&field)[N], const std::string& text) {
  dds::copyBounded(field, text);
}

class ConsoleApiTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tag_ = std::string("rivermap-console-") + info->name() + "-" + std::to_string(::getpid());
    ::setenv("RIVERMAP_DDS_TAG", tag_.c_str(), 1);
  }

  // Starts the console and returns its port, read from the URL line it prints once it listens (0: it did not).
  unsigned short startConsole(const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{kConsole, "--dds-profile", kProfile, "--port", "0", "--server-silent", "1.5"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    console_ = std::make_unique<ChildProcess>(argv, std::vector<std::pair<std::string, std::string>>{{"RIVERMAP_DDS_TAG", tag_}},
                                              path("console.log").string());
    return test::waitForConsolePort(path("console.log"), *console_);
  }

  std::string consoleLog() const {
    std::ifstream in(path("console.log"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }

  // Polls `target` until `ready` holds for its JSON body (10 s at most).
  json waitFor(unsigned short port, const std::string& target, const std::function<bool(const json&)>& ready) {
    json last;
    for (const auto until = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < until;) {
      const auto response = request(port, target);
      if (response.status == 200) {
        last = json::parse(response.body);
        if (ready(last)) return last;
      }
      std::this_thread::sleep_for(50ms);
    }
    ADD_FAILURE() << target << " never became ready; last: " << last.dump();
    return last;
  }

  std::string tag_;
  std::unique_ptr<ChildProcess> console_;
};

// What a boat and a server publish, once each, over real DDS.
class FakeFleet {
 public:
  FakeFleet() : participant_(0, dds::loadProfile(kProfile)) {
    // The console reads every boat's partition ("boat/*"): one of them stands for all.
    status_ = participant_.createWriter(dds::Topic::kBoatStatus, dds::boatPartition("boat-any"));
    pose_ = participant_.createWriter(dds::Topic::kBoatPose, dds::boatPartition("boat-any"));
    server_ = participant_.createWriter(dds::Topic::kServerStatus, dds::kFleetPartition);
    fleet_ = participant_.createWriter(dds::Topic::kFleetStatus, dds::kFleetPartition);
    correction_ = participant_.createWriter(dds::Topic::kCorrection, dds::boatPartition("boat-any"));
    catalog_ = participant_.createWriter(dds::Topic::kTileCatalog, dds::kFleetPartition);
    map_changes_ = participant_.createWriter(dds::Topic::kMapChanges, dds::kFleetPartition);
  }

  void publishMapChanges(const service::MapChangeMessage& message) { dds_write(map_changes_, &message.sample()); }

  void publishBoat(const std::string& boat, double x_m, double y_m) {
    rivermap_msg_BoatPose pose{};
    setString(pose.boat_id, boat);
    setString(pose.frame_id, "map");
    pose.stamp = dds::toStamp(utcNow());
    pose.pose.pose.position_m[0] = x_m;
    pose.pose.pose.position_m[1] = y_m;
    pose.pose.pose.orientation_xyzw[3] = 1.0;
    pose.pose.covariance[0] = pose.pose.covariance[7] = 0.0025;
    pose.mode = rivermap_msg_MODE_OUTDOOR;
    pose.gnss_quality = 4;
    dds_write(pose_, &pose);
    rivermap_msg_BoatStatus status{};
    setString(status.boat_id, boat);
    status.stamp = pose.stamp;
    status.pose = pose.pose;
    status.mode = rivermap_msg_MODE_OUTDOOR;
    status.gnss_quality = 4;
    status.uploads_sent = 12;
    status.corrections_applied = 11;
    status.corrections_refused = 1;
    status.last_correction_age_s = 2.5;
    status.last_correction_latency_ms = 48.0;
    status.last_correction_shift_m = 0.031;
    status.map_version = 7;
    dds_write(status_, &status);
  }

  void publishServer(std::uint64_t answered) {
    rivermap_msg_ServerStatus status{};
    setString(status.server_id, "shore-1");
    status.stamp = dds::toStamp(utcNow());
    status.uptime_s = 42.0;
    status.map_version = 7;
    status.tiles_total = 2;
    status.tiles_loaded = 1;
    status.tile_memory_bytes = 123456;
    status.workers = 2;
    status.requests_answered = answered;
    status.latency_p50_ms = 51.0;
    status.latency_p99_ms = 180.0;
    status.boats_seen = 1;
    dds_write(server_, &status);
  }

  void publishServerViews(const std::string& boat) {
    rivermap_msg_FleetEntry entry{};
    setString(entry.boat_id, boat);
    entry.requests = 12;
    entry.corrections_ok = 11;
    entry.last_status = rivermap_msg_CORRECTION_OK;
    dds_write(fleet_, &entry);
    rivermap_msg_Correction correction{};
    setString(correction.boat_id, boat);
    correction.request_id = 12;
    correction.status = rivermap_msg_CORRECTION_DEGENERATE;
    setString(correction.reason, "degenerate along the bank");
    correction.pose.pose.position_m[0] = 10.5;
    correction.pose.pose.orientation_xyzw[3] = 1.0;
    correction.map_version = 7;
    dds_write(correction_, &correction);
    rivermap_msg_CatalogTile tiles[2]{};
    tiles[0].tile = {0, 0, 7};
    tiles[0].point_count = 1000;
    setString(tiles[0].pcd_sha256, std::string(64, 'a'));
    tiles[1].tile = {1, 0, 3};
    rivermap_msg_TileCatalog catalog{};
    setString(catalog.map_id, "test-river");
    catalog.map_version = 7;
    catalog.tile_size_m = 50.0;
    catalog.tiles._buffer = tiles;
    catalog.tiles._length = catalog.tiles._maximum = 2;
    dds_write(catalog_, &catalog);
  }

  dds_entity_t participant() const { return participant_.handle(); }

 private:
  static double utcNow() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  }
  dds::Participant participant_;
  dds_entity_t status_, pose_, server_, fleet_, correction_, catalog_, map_changes_;
};

TEST_F(ConsoleApiTest, FleetServerBoatsAndTilesFromTheTopics) {
  const unsigned short port = startConsole();
  ASSERT_NE(port, 0) << consoleLog();
  FakeFleet fleet;
  const json fleet_json = waitFor(port, "/api/fleet", [&](const json& j) {
    fleet.publishBoat("boat-7", 12.0, -3.0);
    return j["boats"].size() == 1 && j["boats"][0].contains("mode") && j["boats"][0]["pose"].is_object();  // both topics in
  });
  const json& boat = fleet_json["boats"][0];
  EXPECT_EQ(boat["boat_id"], "boat-7");
  EXPECT_EQ(boat["mode"], "fix");
  EXPECT_DOUBLE_EQ(boat["pose"]["x_m"].get<double>(), 12.0);
  EXPECT_DOUBLE_EQ(boat["pose"]["sigma_major_m"].get<double>(), 0.05);
  EXPECT_EQ(boat["corrections_refused"], 1);
  EXPECT_DOUBLE_EQ(boat["last_correction"]["shift_m"].get<double>(), 0.031);
  EXPECT_EQ(boat["map_version"], 7);

  const json server = waitFor(port, "/api/server", [&](const json& j) {
    fleet.publishServer(100);
    return j["seen"] == true;
  });
  EXPECT_EQ(server["server_id"], "shore-1");
  EXPECT_EQ(server["tile_memory_bytes"], 123456);
  EXPECT_DOUBLE_EQ(server["latency_p99_ms"].get<double>(), 180.0);

  const json detail = waitFor(port, "/api/boats/boat-7", [&](const json& j) {
    fleet.publishServerViews("boat-7");
    return !j["corrections"].empty() && j.contains("server");
  });
  EXPECT_EQ(detail["corrections"][0]["status"], "degenerate");
  EXPECT_EQ(detail["corrections"][0]["reason"], "degenerate along the bank");
  EXPECT_EQ(detail["server"]["requests"], 12);
  EXPECT_FALSE(detail["history"].empty());

  const json tiles = waitFor(port, "/api/tiles", [](const json& j) { return j["tiles"].size() == 2; });
  EXPECT_EQ(tiles["map_id"], "test-river");
  EXPECT_EQ(tiles["tiles"][0]["version"], 7);
  EXPECT_EQ(tiles["tiles"][0]["pcd_sha256"], std::string(64, 'a'));
  EXPECT_EQ(tiles["tiles"][1]["top_view"], false);  // the console was given no map folder

  EXPECT_EQ(request(port, "/api/boats/boat-99").status, 404);
  EXPECT_EQ(request(port, "/api/nothing").status, 404);
  EXPECT_EQ(request(port, "/tiles/0_0.png").status, 404);  // no map folder: no top views
  EXPECT_EQ(request(port, "/api/fleet", "", "POST").status, 405);
  EXPECT_EQ(request(port, "/../../etc/passwd").status, 404);
  const auto page = request(port, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.headers.find("text/html"), std::string::npos);
  EXPECT_NE(page.body.find("rivermap console"), std::string::npos);
}

// The server's list as its own code builds it (MapChangeMessage from the monitor's changes and the map's
// updates), over DDS to the console's API: order, counts, bounds and provenance.
TEST_F(ConsoleApiTest, MapChangesFromTheServersList) {
  const unsigned short port = startConsole();
  ASSERT_NE(port, 0) << consoleLog();
  EXPECT_EQ(json::parse(request(port, "/api/map_changes").body)["from_server"], false);

  map_update::MapChange pending;  // the bigger one, seen by more boats than a sample lists
  pending.kind = map_update::ChangeKind::kAdded;
  pending.voxels.resize(9);
  pending.min_m = Eigen::Vector3d(10.0, 20.0, 0.5);
  pending.max_m = Eigen::Vector3d(11.0, 21.5, 1.0);
  for (int b = 0; b < 20; ++b) pending.provenance.boats.push_back("boat-" + std::to_string(100 + b));
  pending.provenance.days = {19599};  // 2023-08-30
  pending.provenance.first_seen_s = pending.provenance.last_seen_s = 1693390500.25;  // 2023-08-30T10:15:00.250Z
  map_update::MapChange small = pending;
  small.voxels.resize(4);
  small.provenance.boats = {"boat-1"};
  map_update::MapChange persistent;
  persistent.kind = map_update::ChangeKind::kRemoved;
  persistent.persistent = true;
  persistent.voxels.resize(5);
  persistent.provenance.boats = {"boat-1", "boat-2", "boat-3"};
  persistent.provenance.days = {19599, 19600};
  persistent.provenance.voxel_votes_changed = 40;
  persistent.provenance.voxel_votes_same = 2;
  map_update::ChangeMonitorStats stats;
  stats.offered = 30;
  stats.used = 28;
  stats.ignored = 2;
  stats.map_version = 3;
  stats.last_ignored_reason = "no tile near the scan";
  map::MapManifest manifest;
  for (long long version : {2, 3}) {
    map::MapUpdateRecord update;
    update.map_version = version;
    update.applied_utc = "2023-08-31T18:00:0" + std::to_string(version) + "Z";
    update.kind = "removed";
    update.voxels = 17;
    update.points_removed = 433;
    update.boats = {"boat-1", "boat-2", "boat-3"};
    update.days = {"2023-08-30", "2023-08-31"};
    manifest.updates.push_back(update);
  }
  const service::MapChangeMessage message("shore-1", 1693500000.0, {small, pending, persistent}, stats, manifest, 0.5);
  FakeFleet fleet;
  const json list = waitFor(port, "/api/map_changes", [&](const json& j) {
    fleet.publishMapChanges(message);
    return j["from_server"] == true;
  });
  EXPECT_EQ(list["server_id"], "shore-1");
  EXPECT_EQ(list["map_version"], 3);
  EXPECT_EQ(list["scans"]["offered"], 30);
  EXPECT_EQ(list["scans"]["ignored"], 2);
  EXPECT_EQ(list["scans"]["last_ignored_reason"], "no tile near the scan");
  EXPECT_EQ(list["pending"], 2);
  EXPECT_EQ(list["persistent"], 1);
  EXPECT_EQ(list["applied"], 2);
  const json& changes = list["changes"];
  ASSERT_EQ(changes.size(), 5u);
  // Persistent first, then pending (most voxels first), then the applied updates (newest first).
  EXPECT_EQ(changes[0]["state"], "persistent");
  EXPECT_EQ(changes[0]["kind"], "removed");
  EXPECT_EQ(changes[0]["days"], json({"2023-08-30", "2023-08-31"}));
  EXPECT_EQ(changes[0]["votes_changed"], 40);
  EXPECT_EQ(changes[1]["state"], "pending");
  EXPECT_EQ(changes[1]["voxels"], 9);
  EXPECT_EQ(changes[1]["boat_count"], 20);
  EXPECT_EQ(changes[1]["boats"].size(), static_cast<std::size_t>(rivermap_msg_kMaxChangeBoats));
  EXPECT_EQ(changes[1]["boats"][0], "boat-100");
  EXPECT_EQ(changes[1]["first_seen_utc"], "2023-08-30T10:15:00.250Z");
  EXPECT_EQ(changes[1]["min_m"], json({10.0, 20.0, 0.5}));
  EXPECT_FALSE(changes[1].contains("map_version"));
  EXPECT_EQ(changes[2]["voxels"], 4);
  EXPECT_EQ(changes[3]["state"], "applied");
  EXPECT_EQ(changes[3]["map_version"], 3);
  EXPECT_EQ(changes[3]["applied_utc"], "2023-08-31T18:00:03Z");
  EXPECT_EQ(changes[3]["points_removed"], 433);
  EXPECT_EQ(changes[3]["boats"], json({"boat-1", "boat-2", "boat-3"}));
  EXPECT_EQ(changes[4]["map_version"], 2);
}

// More changes than a sample holds: the first kMaxListedChanges go, the counts say how many there are.
TEST(MapChangeMessage, ListsAtMostTheBoundAndCountsAll) {
  std::vector<map_update::MapChange> changes(rivermap_msg_kMaxListedChanges + 10);
  for (std::size_t i = 0; i < changes.size(); ++i) changes[i].voxels.resize(4 + i);
  const service::MapChangeMessage message("shore-1", 0.0, changes, {}, map::MapManifest{}, 0.5);
  const rivermap_msg_MapChangeList& sample = message.sample();
  EXPECT_EQ(sample.pending, changes.size());
  ASSERT_EQ(sample.changes._length, rivermap_msg_kMaxListedChanges);
  EXPECT_EQ(sample.changes._buffer[0].voxels, 4 + changes.size() - 1);  // the largest first
  EXPECT_EQ(sample.changes._buffer[0].boats._length, 0u);
}

TEST_F(ConsoleApiTest, ServerGoneIsAnAlertOnceItsStatusStops) {
  const unsigned short port = startConsole();
  ASSERT_NE(port, 0) << consoleLog();
  {
    FakeFleet fleet;
    waitFor(port, "/api/server", [&](const json& j) {
      fleet.publishServer(1);
      return j["seen"] == true;
    });
  }  // the server's participant is gone
  const auto started = std::chrono::steady_clock::now();
  const json alerts = waitFor(port, "/api/alerts", [](const json& j) {
    return !j["active"].empty() && j["active"][0]["kind"] == "server_gone";
  });
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(took_s, 3.0);  // --server-silent 1.5
  EXPECT_EQ(alerts["log"].size(), 1u);
}

TEST_F(ConsoleApiTest, WebSocketPushesWhatChanged) {
  const unsigned short port = startConsole();
  ASSERT_NE(port, 0) << consoleLog();
  test::ConsoleWebSocket ws(port);
  FakeFleet fleet;
  bool seen = false;
  for (int i = 0; i < 200 && !seen; ++i) {  // the console pushes at least once a second
    fleet.publishBoat("boat-3", 5.0 + i, 1.0);
    const json message = json::parse(ws.read());
    ASSERT_EQ(message["type"], "live");
    for (const auto& b : message["boats"])
      if (b["boat_id"] == "boat-3" && b["pose"].is_object()) seen = true;
  }
  EXPECT_TRUE(seen);
  ws.close();
}

TEST_F(ConsoleApiTest, TokenIsAskedOfEveryRequest) {
  const std::string token = "0123456789abcdef0123";
  std::ofstream(path("token")) << token << "\n";
  const unsigned short port = startConsole({"--token-file", path("token").string()});
  ASSERT_NE(port, 0) << consoleLog();
  const auto none = request(port, "/api/fleet");
  EXPECT_EQ(none.status, 401);
  EXPECT_NE(none.headers.find("WWW-Authenticate: Bearer"), std::string::npos);
  EXPECT_EQ(request(port, "/").status, 401);
  EXPECT_EQ(request(port, "/api/fleet", "Authorization: Bearer wrong-token-wrong-token\r\n").status, 401);
  EXPECT_EQ(request(port, "/api/fleet", "Authorization: Bearer " + token + "\r\n").status, 200);
  EXPECT_EQ(request(port, "/ws", "Upgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
                                  "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n").status, 401);
  const auto by_url = request(port, "/?token=" + token);
  EXPECT_EQ(by_url.status, 200);
  EXPECT_NE(by_url.headers.find("Set-Cookie: rivermap_token=" + token), std::string::npos);
  EXPECT_NE(by_url.headers.find("HttpOnly"), std::string::npos);
  EXPECT_EQ(request(port, "/api/server", "Cookie: rivermap_token=" + token + "\r\n").status, 200);
}

TEST_F(ConsoleApiTest, RefusesToListenBeyondLoopbackWithoutAToken) {
  ChildProcess console({kConsole, "--dds-profile", kProfile, "--listen", "0.0.0.0", "--port", "0"},
                       {{"RIVERMAP_DDS_TAG", tag_}}, path("console.log").string());
  EXPECT_EQ(console.wait(20s), 1);
  EXPECT_NE(consoleLog().find("needs an access token"), std::string::npos) << consoleLog();
  std::ofstream(path("short")) << "abc\n";
  ChildProcess short_token({kConsole, "--dds-profile", kProfile, "--port", "0", "--token-file", path("short").string()},
                           {{"RIVERMAP_DDS_TAG", tag_}}, path("console.log").string());
  EXPECT_EQ(short_token.wait(20s), 1);
  EXPECT_NE(consoleLog().find("shorter than 16 characters"), std::string::npos) << consoleLog();
}

TEST_F(ConsoleApiTest, PublishesNothing) {
  const unsigned short port = startConsole();
  ASSERT_NE(port, 0) << consoleLog();
  FakeFleet fleet;
  // Once the console shows the boat, discovery between the two participants is done.
  waitFor(port, "/api/fleet", [&](const json& j) {
    fleet.publishBoat("boat-1", 0.0, 0.0);
    return j["boats"].size() == 1;
  });
  dds_guid_t own{};
  ASSERT_EQ(dds_get_guid(fleet.participant(), &own), DDS_RETCODE_OK);
  const dds_entity_t publications = dds_create_reader(fleet.participant(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  const dds_entity_t subscriptions = dds_create_reader(fleet.participant(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  std::this_thread::sleep_for(1s);
  auto foreign = [&](dds_entity_t reader) {
    std::vector<std::string> topics;
    void* samples[64] = {nullptr};
    dds_sample_info_t infos[64];
    const int n = dds_read(reader, samples, infos, 64, 64);
    for (int i = 0; i < n; ++i) {
      const auto* endpoint = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      if (infos[i].valid_data && std::memcmp(&endpoint->participant_key, &own, sizeof own) != 0)
        topics.push_back(endpoint->topic_name);
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    return topics;
  };
  EXPECT_EQ(foreign(publications), std::vector<std::string>{}) << "the console must not write any topic";
  EXPECT_GE(foreign(subscriptions).size(), 6u) << "the console reads the status topics";
}

}  // namespace
}  // namespace rivermap::console
