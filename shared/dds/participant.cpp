#include "shared/dds/participant.hpp"

#include <stdexcept>

namespace rivermap::dds {

std::string ddsError(dds_return_t code) { return dds_strretcode(code); }

Participant::Participant(dds_domainid_t domain_id, const std::string& profile_xml) {
  if (!profile_xml.empty()) {
    const dds_entity_t domain = dds_create_domain(domain_id, profile_xml.c_str());
    // Another participant of this process may have created the domain already: it then holds the config.
    if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET)
      throw std::runtime_error("DDS domain " + std::to_string(domain_id) + ": " + ddsError(domain) +
                               " (check the DDS profile)");
    if (domain > 0) domain_ = domain;
  }
  participant_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (participant_ < 0) {
    if (domain_ > 0) dds_delete(domain_);
    throw std::runtime_error("DDS participant on domain " + std::to_string(domain_id) + ": " + ddsError(participant_));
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

dds_entity_t Participant::createWriter(Topic topic) {
  const TopicSpec& spec = topicSpec(topic);
  dds_qos_t* qos = createQos(spec);
  const dds_entity_t writer = dds_create_writer(participant_, topicHandle(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (writer < 0) throw std::runtime_error(std::string("DDS writer of ") + spec.name + ": " + ddsError(writer));
  return writer;
}

dds_entity_t Participant::createReader(Topic topic) {
  const TopicSpec& spec = topicSpec(topic);
  dds_qos_t* qos = createQos(spec);
  const dds_entity_t reader = dds_create_reader(participant_, topicHandle(topic), qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) throw std::runtime_error(std::string("DDS reader of ") + spec.name + ": " + ddsError(reader));
  return reader;
}

}  // namespace rivermap::dds
