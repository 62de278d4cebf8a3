#pragma once
// A DDS domain of a test's own: loopback only, no multicast, unicast discovery on 127.0.0.1 and a discovery
// tag with the test's name and process id, so that concurrent test runs never see each other's traffic.
#include <dds/dds.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>

namespace rivermap::test {

inline std::string loopbackDdsConfig(const std::string& tag) {
  return "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
         "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
         "<Tag>" + tag + "</Tag></Discovery></Domain></CycloneDDS>";
}

class LoopbackDomain {
 public:
  /// `salt` separates several domains of one test process.
  explicit LoopbackDomain(const std::string& test_name, int salt = 0)
      : id_(static_cast<dds_domainid_t>(100 + (::getpid() + salt * 37) % 100)),
        tag_("rivermap-" + test_name + "-" + std::to_string(::getpid()) + "-" + std::to_string(salt)),
        domain_(dds_create_domain(id_, loopbackDdsConfig(tag_).c_str())) {}
  ~LoopbackDomain() {
    if (domain_ > 0) dds_delete(domain_);
  }
  LoopbackDomain(const LoopbackDomain&) = delete;
  LoopbackDomain& operator=(const LoopbackDomain&) = delete;

  bool ok() const { return domain_ > 0; }
  dds_domainid_t id() const { return id_; }
  const std::string& tag() const { return tag_; }
  /// The Cyclone DDS configuration for another process joining this domain (CYCLONEDDS_URI).
  std::string config() const { return loopbackDdsConfig(tag_); }
  dds_entity_t participant() const { return dds_create_participant(id_, nullptr, nullptr); }

 private:
  dds_domainid_t id_;
  std::string tag_;
  dds_entity_t domain_;
};

/// Takes one sample into `sample`, waiting up to `timeout`; the number taken (0 on timeout).
template <typename Sample>
int takeOne(dds_entity_t reader, Sample& sample, std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  void* samples[1] = {&sample};
  dds_sample_info_t info;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const int taken = dds_take(reader, samples, &info, 1, 1);
    if (taken > 0 && info.valid_data) return taken;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

}  // namespace rivermap::test
