#pragma once
// One DDS participant of the service with its writers and readers, created from the topic table so that QoS
// always matches. The domain is created from a profile (deploy/dds/*.xml) on first use in the process.
// Writers and readers live in partitions (docs/dds-topics.md): a boat's own "boat/<id>", every boat's
// "boat/*" (the shore's readers) and "fleet" (what the server tells everyone); DDS Security's permissions
// are granted per partition, so that a boat can neither publish as another nor read another's corrections.
#include <dds/dds.h>

#include <filesystem>
#include <map>
#include <string>

#include "shared/dds/service_topics.hpp"

namespace rivermap::dds {

/// Where a machine keeps its identity (deploy/dds/field.xml names the same default).
inline constexpr const char* kDefaultSecurityFolder = "/etc/rivermap/security";

class Participant {
 public:
  /// `profile_xml`: a Cyclone DDS configuration (see loadProfile); empty for Cyclone's defaults.
  /// `security_folder`: the participant's DDS Security identity (rivermap-pki enrol); empty for a plain
  /// participant, except with a profile that has <Security> (the field profile): that one is secure with
  /// $RIVERMAP_SECURITY_DIR or kDefaultSecurityFolder. Throws InputError for a bad identity (named file and
  /// reason) and std::runtime_error with Cyclone's reason when the domain or participant cannot be created.
  Participant(dds_domainid_t domain_id, const std::string& profile_xml,
              const std::filesystem::path& security_folder = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  bool secure() const { return secure_; }
  /// A new writer / reader of the topic in `partition` (the topic itself is created once per participant).
  dds_entity_t createWriter(Topic topic, const std::string& partition);
  dds_entity_t createReader(Topic topic, const std::string& partition);

 private:
  dds_entity_t topicHandle(Topic topic);
  dds_entity_t groupIn(std::map<std::string, dds_entity_t>& groups, const std::string& partition,
                       dds_entity_t (*create)(dds_entity_t, const dds_qos_t*, const dds_listener_t*), const char* what);
  dds_entity_t publisherIn(const std::string& partition);
  dds_entity_t subscriberIn(const std::string& partition);

  dds_entity_t domain_ = 0;       ///< > 0 only when this participant created the domain
  dds_entity_t participant_ = 0;
  bool secure_ = false;
  std::map<Topic, dds_entity_t> topics_;
  std::map<std::string, dds_entity_t> publishers_, subscribers_;
};

/// Readable text for a Cyclone return code.
std::string ddsError(dds_return_t code);

}  // namespace rivermap::dds
