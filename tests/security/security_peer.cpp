// security_peer: one DDS participant for the security tests, in a process of its own (Cyclone's access
// control holds one identity per process and domain, and a process with a secure participant can have no
// plain one). It joins with --security or plain, tries the entities it is told to and then, for --seconds,
// sails as --boat (uploads every 0.5 s), forges corrections for another boat or uploads claiming another
// boat. It prints what happened as "key value" lines on stdout for the test to read.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client/link/shore_link.hpp"
#include "shared/dds/dds_profile.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/participant.hpp"
#include "shared/dds/scan_codec.hpp"

namespace {

using namespace std::chrono_literals;
using rivermap::dds::Topic;

const std::map<std::string, Topic> kTopics{{"scan_upload", Topic::kScanUpload},   {"correction", Topic::kCorrection},
                                          {"tile_catalog", Topic::kTileCatalog}, {"tile_request", Topic::kTileRequest},
                                          {"tile_chunk", Topic::kTileChunk},     {"boat_status", Topic::kBoatStatus},
                                          {"server_status", Topic::kServerStatus}, {"fleet_status", Topic::kFleetStatus},
                                          {"boat_pose", Topic::kBoatPose},     {"map_changes", Topic::kMapChanges}};

struct Options {
  std::string profile, security, boat, forge_correction_for, forge_upload_as;
  std::vector<std::string> try_writers, try_readers;
  double seconds = 0.0, upload_hz = 2.0;
};

const Eigen::Isometry3d kPrior(Eigen::Translation3d(25.0, 25.0, 1.8));

std::vector<Eigen::Vector3d> wallScan() {
  std::vector<Eigen::Vector3d> points;
  for (double s = -20.0; s < 20.0; s += 0.2)
    for (double z = -0.3; z < 0.6; z += 0.2) points.emplace_back(s, 8.0, z);
  return points;
}

// "topic@partition": prints "writer:topic@partition allowed" or "... refused".
void tryEntity(rivermap::dds::Participant& participant, const std::string& spec, bool writer) {
  const std::size_t at = spec.find('@');
  const auto topic = kTopics.find(spec.substr(0, at));
  if (at == std::string::npos || topic == kTopics.end()) throw std::invalid_argument("not topic@partition: " + spec);
  const std::string partition = spec.substr(at + 1);
  bool allowed = true;
  try {
    if (writer) {
      participant.createWriter(topic->second, partition);
    } else {
      participant.createReader(topic->second, partition);
    }
  } catch (const std::runtime_error&) {
    allowed = false;
  }
  std::printf("%s:%s %s\n", writer ? "writer" : "reader", spec.c_str(), allowed ? "allowed" : "refused");
}

rivermap_msg_ScanUpload uploadOf(const std::string& boat_id, std::uint32_t request, std::vector<std::int16_t>& xyz_q) {
  rivermap::dds::encodeScan(wallScan(), rivermap::dds::kDefaultScanScale_m, xyz_q);
  rivermap_msg_ScanUpload upload{};
  rivermap::dds::copyBounded(upload.boat_id, boat_id);
  upload.request_id = request;
  upload.scan_stamp = rivermap::dds::toStamp(1000.0 + request);
  upload.scale_m = rivermap::dds::kDefaultScanScale_m;
  rivermap::dds::toMessage(kPrior, rivermap::dds::Matrix6d::Identity() * 0.01, upload.prior);
  upload.xyz_q._buffer = xyz_q.data();
  upload.xyz_q._length = upload.xyz_q._maximum = static_cast<std::uint32_t>(xyz_q.size());
  return upload;
}

rivermap_msg_Correction forgedCorrection(const std::string& boat_id, std::uint32_t request) {
  rivermap_msg_Correction forged{};
  rivermap::dds::copyBounded(forged.boat_id, boat_id);
  forged.request_id = request;
  forged.status = rivermap_msg_CORRECTION_OK;
  rivermap::dds::copyBounded(forged.reason, "forged");
  Eigen::Isometry3d moved = kPrior;
  moved.translation().x() += 30.0;
  rivermap::dds::toMessage(moved, rivermap::dds::Matrix6d::Identity() * 1e-4, forged.pose);
  return forged;
}

// As --boat: uploads at --upload-hz, counts the server's answers, its throttle notices and any forged one taken.
void sail(const Options& o, const std::string& profile_xml) {
  rivermap::link::ShoreLinkConfig config;
  config.boat_id = o.boat;
  config.dds_profile_xml = profile_xml;
  config.security_folder = o.security;
  rivermap::link::ShoreLink link(config);
  std::size_t answered = 0, forged_taken = 0, throttle_notices = 0, sent = 0;
  auto count = [&] {
    for (const auto& c : link.takeCorrections()) {
      if (c.reason == "forged") {
        ++forged_taken;
      } else if (c.reason.rfind("throttled", 0) == 0) {
        ++throttle_notices;
      } else {
        ++answered;
      }
    }
  };
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / o.upload_hz));
  const auto scan = wallScan();
  auto next = std::chrono::steady_clock::now();
  for (const auto until = next + std::chrono::duration<double>(o.seconds); std::chrono::steady_clock::now() < until;) {
    if (std::chrono::steady_clock::now() >= next) {
      ++sent;
      link.upload(static_cast<std::uint32_t>(sent), 1000.0 + static_cast<double>(sent), kPrior,
                  rivermap::dds::Matrix6d::Identity() * 0.01, scan);
      next += period;
    }
    count();
    std::this_thread::sleep_until(std::min(next, std::chrono::steady_clock::now() + 20ms));
  }
  std::this_thread::sleep_for(1s);  // answers on their way
  count();
  const double age_s = link.secondsSinceServerStatus();
  std::printf("sent %zu\nanswered %zu\nthrottle_notices %zu\nforged_taken %zu\nserver_heard %s\n", sent, answered,
              throttle_notices, forged_taken, age_s >= 0.0 ? "yes" : "no");
}

// Writes forged corrections for another boat, or uploads claiming another boat from its own partition.
void forge(const Options& o, rivermap::dds::Participant& participant) {
  dds_entity_t writer = 0;
  try {
    writer = o.forge_correction_for.empty()
                 ? participant.createWriter(Topic::kScanUpload, rivermap::dds::boatPartition(o.boat))
                 : participant.createWriter(Topic::kCorrection, rivermap::dds::boatPartition(o.forge_correction_for));
  } catch (const std::runtime_error& error) {
    std::printf("forge_writer refused\n");
    return;
  }
  std::size_t written = 0;
  std::uint32_t request = 0;
  std::vector<std::int16_t> xyz_q;
  for (const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.seconds);
       std::chrono::steady_clock::now() < until;) {
    ++request;
    dds_return_t rc = 0;
    if (o.forge_correction_for.empty()) {
      const auto upload = uploadOf(o.forge_upload_as, request, xyz_q);
      rc = dds_write(writer, &upload);
    } else {
      const auto correction = forgedCorrection(o.forge_correction_for, request);
      rc = dds_write(writer, &correction);
    }
    if (rc == DDS_RETCODE_OK) ++written;
    std::this_thread::sleep_for(500ms);
  }
  std::printf("forge_writer allowed\nforged_written %zu\n", written);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"security_peer: one DDS participant for the security tests (tests/security)"};
  Options o;
  app.add_option("--dds-profile", o.profile, "Cyclone DDS profile")->required();
  app.add_option("--security", o.security, "identity folder; none: a plain participant");
  app.add_option("--boat", o.boat, "sail as this boat (uploads every 0.5 s) or, with --forge-upload-as, forge from its partition");
  app.add_option("--try-writer", o.try_writers, "topic@partition: try to make this writer");
  app.add_option("--try-reader", o.try_readers, "topic@partition: try to make this reader");
  app.add_option("--forge-correction-for", o.forge_correction_for, "write forged corrections into this boat's partition");
  app.add_option("--forge-upload-as", o.forge_upload_as, "write uploads claiming this boat id (in --boat's partition)");
  app.add_option("--seconds", o.seconds, "how long to sail or forge");
  app.add_option("--upload-hz", o.upload_hz, "--boat: uploads per second")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string profile_xml = rivermap::dds::loadProfile(o.profile);
    if (!o.try_writers.empty() || !o.try_readers.empty()) {
      rivermap::dds::Participant participant(0, profile_xml, o.security);
      for (const auto& spec : o.try_writers) tryEntity(participant, spec, true);
      for (const auto& spec : o.try_readers) tryEntity(participant, spec, false);
    }
    if (!o.forge_correction_for.empty() || !o.forge_upload_as.empty()) {
      rivermap::dds::Participant participant(0, profile_xml, o.security);
      forge(o, participant);
    } else if (!o.boat.empty()) {
      sail(o, profile_xml);
    }
  } catch (const std::exception& error) {
    std::printf("error %s\n", error.what());
    std::fflush(stdout);
    return 1;
  }
  std::fflush(stdout);
  return 0;
}
