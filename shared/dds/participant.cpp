#include "shared/dds/participant.hpp"

#include <cstdlib>
#include <stdexcept>

#include "shared/core/input_error.hpp"
#include "shared/dds/security_identity.hpp"

namespace rivermap::dds {

std::string ddsError(dds_return_t code) { return dds_strretcode(code); }

namespace {

// A profile with <Security> and no folder given: the folder the field profile names by default.
std::filesystem::path defaultSecurityFolder() {
  const char* folder = std::getenv("RIVERMAP_SECURITY_DIR");
  return folder != nullptr && *folder != '\0' ? folder : kDefaultSecurityFolder;
}

dds_qos_t* participantQos(const std::string& profile_xml, std::filesystem::path security_folder) {
  if (security_folder.empty()) {
    if (!profileEnablesSecurity(profile_xml)) return nullptr;
    security_folder = defaultSecurityFolder();
  }
  const SecurityIdentity identity = loadSecurityIdentity(security_folder);
  dds_qos_t* qos = dds_create_qos();
  addSecurityProperties(identity, qos);
  return qos;
}

}  // namespace

Participant::Participant(dds_domainid_t domain_id, const std::string& profile_xml,
                         const std::filesystem::path& security_folder) {
  dds_qos_t* qos = participantQos(profile_xml, security_folder);
  secure_ = qos != nullptr;
  if (!profile_xml.empty()) {
    const dds_entity_t domain = dds_create_domain(domain_id, profile_xml.c_str());
    // Another participant of this process may have created the domain already: it then holds the config.
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      dds_delete_qos(qos);
      throw std::runtime_error("DDS domain " + std::to_string(domain_id) + ": " + ddsError(domain) +
                               " (check the DDS profile)");
    }
    if (domain > 0) domain_ = domain;
  }
  participant_ = dds_create_participant(domain_id, qos, nullptr);
  dds_delete_qos(qos);
  if (participant_ < 0) {
    if (domain_ > 0) dds_delete(domain_);
    throw std::runtime_error("DDS participant on domain " + std::to_string(domain_id) + ": " + ddsError(participant_) +
                             (secure_ ? " (DDS Security refused the identity " + security_folder.string() +
                                            ": Cyclone's log says why; is the governance signed by this "
                                            "permissions CA?)"
                                      : ""));
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  if (domain_ > 0) dds_delete(domain_);
}

dds_entity_t Participant::topicHandle(Topic topic) {
  const auto found = topics_.find(topic);
  if (found != topics_.end()) return found->second;
  const TopicSpec& spec = topicSpec(topic);
  dds_qos_t* qos = createQos(spec);
  const dds_entity_t handle = dds_create_topic(participant_, spec.type, spec.name, qos, nullptr);
  dds_delete_qos(qos);
  if (handle < 0) throw std::runtime_error(std::string("DDS topic ") + spec.name + ": " + ddsError(handle));
  topics_.emplace(topic, handle);
  return handle;
}

// The publisher or subscriber of a partition, made on first use (`create` is dds_create_publisher or
// dds_create_subscriber).
dds_entity_t Participant::groupIn(std::map<std::string, dds_entity_t>& groups, const std::string& partition,
                                  dds_entity_t (*create)(dds_entity_t, const dds_qos_t*, const dds_listener_t*),
                                  const char* what) {
  const auto found = groups.find(partition);
  if (found != groups.end()) return found->second;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_partition1(qos, partition.c_str());
  const dds_entity_t group = create(participant_, qos, nullptr);
  dds_delete_qos(qos);
  if (group < 0) throw std::runtime_error(std::string("DDS ") + what + " in partition " + partition + ": " + ddsError(group));
  groups.emplace(partition, group);
  return group;
}

dds_entity_t Participant::publisherIn(const std::string& partition) {
  return groupIn(publishers_, partition, dds_create_publisher, "publisher");
}

dds_entity_t Participant::subscriberIn(const std::string& partition) {
  return groupIn(subscribers_, partition, dds_create_subscriber, "subscriber");
}

dds_entity_t Participant::createWriter(Topic topic, const std::string& partition) {
  const TopicSpec& spec = topicSpec(topic);
  dds_qos_t* qos = createQos(spec);
  const dds_entity_t writer = dds_create_writer(publisherIn(partition), topicHandle(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0)
    throw std::runtime_error(std::string("DDS writer of ") + spec.name + " in partition " + partition + ": " +
                             ddsError(writer) + (secure_ ? " (not in this participant's permissions?)" : ""));
  return writer;
}

dds_entity_t Participant::createReader(Topic topic, const std::string& partition) {
  const TopicSpec& spec = topicSpec(topic);
  dds_qos_t* qos = createQos(spec);
  const dds_entity_t reader = dds_create_reader(subscriberIn(partition), topicHandle(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0)
    throw std::runtime_error(std::string("DDS reader of ") + spec.name + " in partition " + partition + ": " +
                             ddsError(reader) + (secure_ ? " (not in this participant's permissions?)" : ""));
  return reader;
}

}  // namespace rivermap::dds
