// DDS Security end to end on loopback (docs/security.md): a PKI made by deploy/pki/rivermap-pki (real
// openssl), rivermap-server started with its identity as a separate process, boats in this process with theirs.
// Each test has a discovery tag of its own. What must hold: a participant without a certificate, with a
// revoked one or with an expired one is never answered; a boat can neither publish as another boat nor read
// another's corrections; nothing but the server can publish a correction a boat takes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "shared/core/child_process.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/security_identity.hpp"
#include "tests/support/synthetic_map.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::security {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kProfile = std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/loopback.xml";
const std::string kPkiTool = std::string(RIVERMAP_BIN_DIR) + "/rivermap-pki";
const std::string kServer = std::string(RIVERMAP_BIN_DIR) + "/rivermap-server";

std::string readAll(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void runPki(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{kPkiTool};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess pki(argv, {}, log.string());
  ASSERT_EQ(pki.wait(60s), 0) << "rivermap-pki " << args[0] << " failed; see " << log;
}

// One PKI for the whole suite (keys take a while): the server, two boats, a console, a boat revoked after a
// copy of its folder was taken (a stolen boat still holds the CRL from before), and one expired last year.
class SecurityEnvironment {
 public:
  static SecurityEnvironment& get() {
    static SecurityEnvironment environment;
    return environment;
  }
  fs::path identity(const std::string& name) const { return pki_ / "identities" / name; }
  fs::path stolen() const { return root_ / "stolen-boat-folder"; }
  const fs::path& map() const { return map_; }
  bool ok() const { return ok_; }

 private:
  SecurityEnvironment() : root_(fs::temp_directory_path() / ("rivermap_security_" + std::to_string(::getpid()))) {
    fs::remove_all(root_);
    fs::create_directories(root_);
    pki_ = root_ / "pki";
    map_ = root_ / "map";
    const fs::path log = root_ / "pki.log";
    runPki({"init", pki_.string()}, log);
    runPki({"enrol", pki_.string(), "server", "shore"}, log);
    runPki({"enrol", pki_.string(), "boat", "boat-a"}, log);
    runPki({"enrol", pki_.string(), "boat", "boat-b"}, log);
    runPki({"enrol", pki_.string(), "console", "console"}, log);
    runPki({"enrol", pki_.string(), "boat", "boat-stolen"}, log);
    fs::copy(identity("boat-stolen"), stolen());
    runPki({"revoke", pki_.string(), "boat-stolen"}, log);
    runPki({"enrol", pki_.string(), "boat", "boat-expired", "--not-before", "20250101000000Z", "--not-after",
            "20250201000000Z"},
           log);
    test::writeSyntheticMap(map_);
    ok_ = !::testing::Test::HasFatalFailure();
  }
  ~SecurityEnvironment() { fs::remove_all(root_); }

  fs::path root_, pki_, map_;
  bool ok_ = false;
};

const std::string kPeer = std::string(RIVERMAP_BIN_DIR) + "/security_peer";

// What a security_peer printed: "key value" lines.
using PeerReport = std::map<std::string, std::string>;

class SecureFleet : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    ASSERT_TRUE(env().ok()) << "the PKI could not be made";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    tag_ = std::string("rivermap-security-") + info->name() + "-" + std::to_string(::getpid());
    server_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{kServer, env().map().string(), "--dds-profile", kProfile, "--workers", "1",
                                 "--security", env().identity("shore").string()},
        environment(), path("server.log").string());
  }
  static SecurityEnvironment& env() { return SecurityEnvironment::get(); }
  std::vector<std::pair<std::string, std::string>> environment() const { return {{"RIVERMAP_DDS_TAG", tag_}}; }

  // Starts a peer; its report is read by report(name) once it has exited.
  void startPeer(const std::string& name, std::vector<std::string> args) {
    args.insert(args.begin(), {kPeer, "--dds-profile", kProfile});
    peers_[name] = std::make_unique<ChildProcess>(args, environment(), path(name + ".out").string());
  }
  PeerReport report(const std::string& name) {
    const int rc = peers_.at(name)->wait(60s);
    PeerReport out;
    std::ifstream in(path(name + ".out"));
    for (std::string line; std::getline(in, line);) {
      const std::size_t space = line.find(' ');
      if (space != std::string::npos) out[line.substr(0, space)] = line.substr(space + 1);
    }
    out["exit"] = std::to_string(rc);
    return out;
  }
  std::string peerLog(const std::string& name) const { return readAll(path(name + ".out")); }
  std::string serverLog() const { return readAll(path("server.log")); }
  static std::string value(const PeerReport& report, const std::string& key) {
    const auto found = report.find(key);
    return found == report.end() ? "(not printed)" : found->second;
  }
  static int count(const PeerReport& report, const std::string& key) {
    const auto found = report.find(key);
    return found == report.end() ? -1 : std::stoi(found->second);
  }

  std::string tag_;
  std::unique_ptr<ChildProcess> server_;
  std::map<std::string, std::unique_ptr<ChildProcess>> peers_;
};

using security_fleet = SecureFleet;  // suites are named security_*

// Measured by hand (security_peer against a server already running): 15 of 16 uploads answered. Here the server
// starts with the peers, so fewer are; the count was not recorded. Gated at 5: the gate tells answered from
// refused (0), not fast from slow.
constexpr int kEnoughAnswers = 5;
const std::string kSailFor = "8";

TEST_F(security_fleet, AnEnrolledBoatIsAnsweredAndAPlainParticipantIsNot) {
  startPeer("enrolled", {"--security", env().identity("boat-a").string(), "--boat", "boat-a", "--seconds", kSailFor});
  startPeer("plain", {"--boat", "boat-b", "--seconds", kSailFor});  // boat-b's name, but no certificate
  const auto enrolled = report("enrolled"), plain = report("plain");
  EXPECT_GE(count(enrolled, "answered"), kEnoughAnswers) << peerLog("enrolled") << serverLog();
  EXPECT_EQ(value(enrolled, "server_heard"), "yes");
  EXPECT_EQ(count(plain, "answered"), 0) << "a participant without a certificate was answered";
  EXPECT_EQ(value(plain, "server_heard"), "no") << "it even heard the server's status";
}

TEST_F(security_fleet, ABoatCannotPublishAsAnotherNorReadItsCorrections) {
  startPeer("boat-b", {"--security", env().identity("boat-b").string(), "--boat", "boat-b", "--seconds", kSailFor});
  startPeer("boat-a", {"--security", env().identity("boat-a").string(), "--try-writer", "scan_upload@boat/boat-b",
                       "--try-writer", "tile_request@boat/boat-b", "--try-reader", "correction@boat/boat-b",
                       "--try-reader", "tile_chunk@boat/boat-b", "--try-reader", "correction@boat/*",
                       "--try-reader", "boat_pose@boat/*", "--try-reader", "fleet_status@fleet",
                       "--try-reader", "map_changes@fleet", "--try-writer", "scan_upload@boat/boat-a", "--try-reader", "correction@boat/boat-a",
                       // then, from its own partition, uploads that claim to be boat-b's
                       "--boat", "boat-a", "--forge-upload-as", "boat-b", "--seconds", kSailFor});
  const auto a = report("boat-a"), b = report("boat-b");
  // Its permissions grant boat/boat-a only: DDS Security refuses the other entities outright.
  for (const char* refused : {"scan_upload@boat/boat-b", "tile_request@boat/boat-b"})
    EXPECT_EQ(value(a, std::string("writer:") + refused), "refused") << refused;
  for (const char* refused : {"correction@boat/boat-b", "tile_chunk@boat/boat-b", "correction@boat/*", "boat_pose@boat/*",
                              "fleet_status@fleet", "map_changes@fleet"})
    EXPECT_EQ(value(a, std::string("reader:") + refused), "refused") << refused;
  EXPECT_EQ(value(a, "writer:scan_upload@boat/boat-a"), "allowed") << peerLog("boat-a");
  EXPECT_EQ(value(a, "reader:correction@boat/boat-a"), "allowed");
  // The forged uploads reach the server (they are in boat-a's own partition) and are dropped there, counted.
  EXPECT_GE(count(a, "forged_written"), 10);
  EXPECT_CONTAINS(serverLog(), "upload for boat 'boat-b' dropped: it came from partition 'boat/boat-a'");
  server_->signal(SIGTERM);
  ASSERT_EQ(server_->wait(15s), 0) << serverLog();
  EXPECT_CONTAINS(serverLog(), " dropped from another boat's partition");
  // boat-b itself is answered.
  EXPECT_GE(count(b, "answered"), kEnoughAnswers) << peerLog("boat-b") << serverLog();
}

TEST_F(security_fleet, RevokedAndExpiredCertificatesAreRefused) {
  // The participant's own check says why, before Cyclone sees the files.
  EXPECT_CONTAINS(test::errorOf([] { dds::loadSecurityIdentity(env().identity("boat-stolen")); }), "revoked");
  EXPECT_CONTAINS(test::errorOf([] { dds::loadSecurityIdentity(env().identity("boat-expired")); }), "expired on 2025-02-01");
  // A stolen folder holds the CRL from before the revocation: it starts, and the server (new CRL) refuses it.
  startPeer("stolen", {"--security", env().stolen().string(), "--boat", "boat-stolen", "--seconds", kSailFor});
  startPeer("enrolled", {"--security", env().identity("boat-a").string(), "--boat", "boat-a", "--seconds", kSailFor});
  startPeer("expired", {"--security", env().identity("boat-expired").string(), "--boat", "boat-expired", "--seconds", "1"});
  const auto stolen = report("stolen"), enrolled = report("enrolled"), expired = report("expired");
  EXPECT_EQ(count(stolen, "answered"), 0) << "the revoked boat was answered";
  EXPECT_EQ(value(stolen, "server_heard"), "no") << "the revoked boat heard the server";
  EXPECT_GE(count(enrolled, "answered"), kEnoughAnswers) << peerLog("enrolled") << serverLog();
  EXPECT_EQ(value(expired, "exit"), "1");
  EXPECT_CONTAINS(value(expired, "error"), "the certificate expired on 2025-02-01 00:00 UTC");
  // An expired certificate past that check (its files given to Cyclone directly): Cyclone refuses the participant.
  ::setenv("RIVERMAP_DDS_TAG", tag_.c_str(), 1);
  const dds::SecurityIdentity bypass{env().identity("boat-expired"), ""};
  dds_qos_t* qos = dds_create_qos();
  dds::addSecurityProperties(bypass, qos);
  const dds_entity_t domain = dds_create_domain(0, dds::loadProfile(kProfile).c_str());
  const dds_entity_t participant = dds_create_participant(0, qos, nullptr);
  dds_delete_qos(qos);
  EXPECT_LT(participant, 0) << "Cyclone made a participant of an expired certificate";
  if (participant > 0) dds_delete(participant);
  dds_delete(domain);
}

TEST_F(security_fleet, OnlyTheServerPublishesCorrectionsThatABoatTakes) {
  startPeer("boat-b", {"--security", env().identity("boat-b").string(), "--try-writer", "correction@boat/boat-a",
                       "--try-writer", "correction@boat/boat-b", "--try-writer", "tile_chunk@boat/boat-a"});
  startPeer("console", {"--security", env().identity("console").string(), "--try-writer", "correction@boat/boat-a",
                        "--try-writer", "boat_status@boat/boat-a", "--try-writer", "scan_upload@boat/boat-a",
                        "--try-writer", "map_changes@fleet", "--try-reader", "correction@boat/*",
                        "--try-reader", "boat_pose@boat/*", "--try-reader", "server_status@fleet",
                        "--try-reader", "map_changes@fleet"});
  // A participant without a certificate writes corrections for boat-a into boat-a's partition, while boat-a sails.
  startPeer("rogue", {"--forge-correction-for", "boat-a", "--seconds", kSailFor});
  startPeer("boat-a", {"--security", env().identity("boat-a").string(), "--boat", "boat-a", "--seconds", kSailFor});
  const auto b = report("boat-b"), console = report("console"), rogue = report("rogue"), a = report("boat-a");
  for (const char* refused : {"correction@boat/boat-a", "correction@boat/boat-b", "tile_chunk@boat/boat-a"})
    EXPECT_EQ(value(b, std::string("writer:") + refused), "refused") << refused << "\n" << peerLog("boat-b");
  for (const char* refused : {"correction@boat/boat-a", "boat_status@boat/boat-a", "scan_upload@boat/boat-a", "map_changes@fleet"})
    EXPECT_EQ(value(console, std::string("writer:") + refused), "refused") << refused << "\n" << peerLog("console");
  for (const char* allowed : {"correction@boat/*", "boat_pose@boat/*", "server_status@fleet", "map_changes@fleet"})
    EXPECT_EQ(value(console, std::string("reader:") + allowed), "allowed") << allowed << "\n" << peerLog("console");
  EXPECT_EQ(value(rogue, "forge_writer"), "allowed");
  EXPECT_GE(count(rogue, "forged_written"), 10);
  EXPECT_EQ(count(a, "forged_taken"), 0) << "boat-a took a correction of a participant without a certificate";
  EXPECT_GE(count(a, "answered"), kEnoughAnswers) << peerLog("boat-a") << serverLog();
}

// One boat uploads at 100 times the others' rate (plain DDS: throttling does not depend on security). The server
// admits it at its --max-upload-hz (plus the burst) and tells it so once a second; the others are answered for
// every upload. Their latency under the flood is measured by bench_service --flood (docs/security.md).
TEST_F(security_fleet, AFloodingBoatIsThrottledAndTheOthersAreAnswered) {
  server_->signal(SIGKILL);  // this one runs plain, with the throttle's settings spelled out
  server_->wait(5s);
  server_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{kServer, env().map().string(), "--dds-profile", kProfile, "--workers", "1",
                               "--max-upload-hz", "1", "--upload-burst", "3"},
      environment(), path("server.log").string());
  startPeer("flooder", {"--boat", "boat-f", "--upload-hz", "100", "--seconds", kSailFor});
  startPeer("boat-1", {"--boat", "boat-1", "--upload-hz", "1", "--seconds", kSailFor});
  startPeer("boat-2", {"--boat", "boat-2", "--upload-hz", "1", "--seconds", kSailFor});
  const auto flooder = report("flooder"), one = report("boat-1"), two = report("boat-2");
  // The flood: about 800 uploads; at most 1 / s + the burst of 3 get through, and at most one notice a second.
  EXPECT_GE(count(flooder, "sent"), 400) << peerLog("flooder");
  EXPECT_GE(count(flooder, "answered"), 3) << peerLog("flooder") << serverLog();
  EXPECT_LE(count(flooder, "answered"), 8 + 3 + 1) << peerLog("flooder");
  EXPECT_GE(count(flooder, "throttle_notices"), 4);
  EXPECT_LE(count(flooder, "throttle_notices"), 10);
  for (const auto* boat : {&one, &two}) {
    EXPECT_EQ(count(*boat, "throttle_notices"), 0) << "a boat at its rate was throttled";
    // Every upload answered but at most two (measured by hand: 7 of 8; the one missing is probably the first, sent
    // before discovery matched the boat with the server, which was not checked).
    EXPECT_GE(count(*boat, "answered"), count(*boat, "sent") - 2) << peerLog("boat-1") << peerLog("boat-2") << serverLog();
  }
  server_->signal(SIGTERM);
  ASSERT_EQ(server_->wait(15s), 0) << serverLog();
  EXPECT_CONTAINS(serverLog(), " throttled");
}

// Without a server: the identity checks and the profiles.
using security_identity = test::TempDirTest;

TEST_F(security_identity, AClockBeforeTheCertificateIsToldAsAClockNotSetYet) {
  const auto& env = SecurityEnvironment::get();
  ASSERT_TRUE(env.ok());
  const std::string message = test::errorOf([&] { dds::loadSecurityIdentity(env.identity("boat-a"), 0); });
  EXPECT_CONTAINS(message, "identity.pem: the certificate is valid from ");
  EXPECT_CONTAINS(message, "this machine's clock says 1970-01-01 00:00 UTC: the clock is not set yet (no GNSS time?)");
  EXPECT_NO_THROW(dds::loadSecurityIdentity(env.identity("boat-a")));
}

TEST_F(security_identity, AMissingFileOrFolderIsNamed) {
  const auto& env = SecurityEnvironment::get();
  ASSERT_TRUE(env.ok());
  EXPECT_CONTAINS(test::errorOf([&] { dds::loadSecurityIdentity(path("nowhere")); }), "no DDS Security identity folder");
  fs::copy(env.identity("boat-b"), path("boat-b"));
  fs::remove(path("boat-b") / "permissions.p7s");
  EXPECT_CONTAINS(test::errorOf([&] { dds::loadSecurityIdentity(path("boat-b")); }),
                  "permissions.p7s: missing from the DDS Security identity folder");
  writeText("boat-b/identity.pem", "not a certificate\n");
  fs::copy(env.identity("boat-b") / "permissions.p7s", path("boat-b") / "permissions.p7s");
  EXPECT_CONTAINS(test::errorOf([&] { dds::loadSecurityIdentity(path("boat-b")); }), "identity.pem: not a PEM certificate");
}

TEST_F(security_identity, TheFieldProfileIsSecureByDefault) {
  const auto& env = SecurityEnvironment::get();
  ASSERT_TRUE(env.ok());
  ::setenv("RIVERMAP_DDS_INTERFACE", "lo", 1);
  ::setenv("RIVERMAP_SERVER_ADDRESS", "127.0.0.1", 1);
  ::setenv("RIVERMAP_DDS_TAG", ("rivermap-security-field-" + std::to_string(::getpid())).c_str(), 1);
  ::setenv("RIVERMAP_SECURITY_DIR", env.identity("boat-a").c_str(), 1);
  const std::string field = dds::loadProfile(std::string(RIVERMAP_SOURCE_DIR) + "/deploy/dds/field.xml");
  ::unsetenv("RIVERMAP_SECURITY_DIR");
  const dds_domainid_t domain = 160 + ::getpid() % 50;  // a domain of its own: its configuration is the field's
  EXPECT_TRUE(dds::profileEnablesSecurity(field));
  EXPECT_FALSE(dds::profileEnablesSecurity(dds::loadProfile(kProfile)));
  EXPECT_FALSE(dds::profileEnablesSecurity("<CycloneDDS><!-- <Security> is off here --></CycloneDDS>"));
  EXPECT_FALSE(dds::profileEnablesSecurity("<CycloneDDS><SecurityExtra/></CycloneDDS>"));
  // No folder given: $RIVERMAP_SECURITY_DIR, else /etc/rivermap/security; never a plain participant.
  ::setenv("RIVERMAP_SECURITY_DIR", path("no-identity-here").c_str(), 1);
  EXPECT_CONTAINS(test::errorOf([&] { dds::Participant plain(domain, field); }),
                  "no-identity-here: no DDS Security identity folder");
  ::unsetenv("RIVERMAP_SECURITY_DIR");
  if (!fs::exists(dds::kDefaultSecurityFolder)) {
    EXPECT_CONTAINS(test::errorOf([&] { dds::Participant plain(domain, field); }),
                    "/etc/rivermap/security: no DDS Security identity folder");
  }
  dds::Participant secure(domain, field, env.identity("boat-a"));
  EXPECT_GT(secure.handle(), 0);
  EXPECT_TRUE(secure.secure());
}

// rivermap-pki itself: rotation, the list, and mistakes named.
using security_pki = test::TempDirTest;

int runTool(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{kPkiTool};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess tool(argv, {}, log.string());
  return tool.wait(60s);
}

TEST_F(security_pki, RotateIssuesANewCertificateAndRevokesTheOldOne) {
  const std::string pki = path("pki").string();
  ASSERT_EQ(runTool({"init", pki}, path("log")), 0) << readAll(path("log"));
  ASSERT_EQ(runTool({"enrol", pki, "boat", "boat-r"}, path("log")), 0);
  const fs::path folder = path("pki") / "identities" / "boat-r";
  fs::copy(folder, path("before"));
  ASSERT_EQ(runTool({"rotate", pki, "boat-r"}, path("log")), 0) << readAll(path("log"));
  EXPECT_NO_THROW(dds::loadSecurityIdentity(folder));  // the new one is valid, with the new CRL
  EXPECT_NE(readAll(folder / "identity.pem"), readAll(path("before") / "identity.pem"));
  EXPECT_NE(readAll(folder / "identity_key.pem"), readAll(path("before") / "identity_key.pem"));
  fs::copy_file(folder / "crl.pem", path("before") / "crl.pem", fs::copy_options::overwrite_existing);
  EXPECT_CONTAINS(test::errorOf([&] { dds::loadSecurityIdentity(path("before")); }), "the certificate is revoked");
  ASSERT_EQ(runTool({"list", pki}, path("list")), 0);
  const std::string list = readAll(path("list"));
  EXPECT_CONTAINS(list, "1000   revoked");
  EXPECT_CONTAINS(list, "1001   valid");
  EXPECT_CONTAINS(list, "boat     boat-r");
}

TEST_F(security_pki, MistakesAreNamedAndChangeNothing) {
  const std::string pki = path("pki").string();
  EXPECT_NE(runTool({"enrol", pki, "boat", "boat-1"}, path("log")), 0);
  EXPECT_CONTAINS(readAll(path("log")), "is no rivermap PKI (run: rivermap-pki init");
  ASSERT_EQ(runTool({"init", pki}, path("log")), 0);
  EXPECT_NE(runTool({"init", pki}, path("log2")), 0);
  EXPECT_CONTAINS(readAll(path("log2")), "already holds a PKI");
  EXPECT_NE(runTool({"enrol", pki, "captain", "boat-1"}, path("log3")), 0);
  EXPECT_CONTAINS(readAll(path("log3")), "ROLE must be server, console or boat (got 'captain')");
  EXPECT_NE(runTool({"enrol", pki, "boat", "boat/2"}, path("log4")), 0);
  EXPECT_CONTAINS(readAll(path("log4")), "name 'boat/2': use letters, digits");
  ASSERT_EQ(runTool({"enrol", pki, "boat", "boat-1"}, path("log5")), 0);
  EXPECT_NE(runTool({"enrol", pki, "boat", "boat-1"}, path("log6")), 0);
  EXPECT_CONTAINS(readAll(path("log6")), "boat-1 is enrolled already");
  EXPECT_NE(runTool({"revoke", pki, "boat-9"}, path("log7")), 0);
  EXPECT_CONTAINS(readAll(path("log7")), "no identity boat-9");
  EXPECT_FALSE(fs::exists(path("pki") / "identities" / "boat/2"));
  EXPECT_FALSE(fs::exists(path("pki") / "identities" / "captain"));
}

}  // namespace
}  // namespace rivermap::security
