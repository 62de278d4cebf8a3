#pragma once
// One DDS participant of the service with its writers and readers, created from the topic table so that QoS
// always matches. The domain is created from a profile (deploy/dds/*.xml) on first use in the process.
#include <dds/dds.h>

#include <map>
#include <string>

#include "shared/dds/service_topics.hpp"

namespace rivermap::dds {

class Participant {
 public:
  /// `profile_xml`: a Cyclone DDS configuration (see loadProfile); empty for Cyclone's defaults.
  /// Throws std::runtime_error with Cyclone's reason when the domain or participant cannot be created.
  Participant(dds_domainid_t domain_id, const std::string& profile_xml);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t handle() const { return participant_; }
  /// A new writer / reader of the topic (the topic itself is created once per participant).
  dds_entity_t createWriter(Topic topic);
  dds_entity_t createReader(Topic topic);

 private:
  dds_entity_t topicHandle(Topic topic);

  dds_entity_t domain_ = 0;       ///< > 0 only when this participant created the domain
  dds_entity_t participant_ = 0;
  std::map<Topic, dds_entity_t> topics_;
};

/// Readable text for a Cyclone return code.
std::string ddsError(dds_return_t code);

}  // namespace rivermap::dds
