#pragma once
// The service's topics: name, type and QoS in one table (docs/dds-topics.md explains each choice), so that
// the server, the boats and the console can never disagree on a topic's QoS.
#include <dds/dds.h>

#include <string>

namespace rivermap::dds {

enum class Topic {
  kScanUpload, kCorrection, kTileCatalog, kTileRequest, kTileChunk, kBoatStatus, kServerStatus, kFleetStatus,
  kBoatPose, kMapChanges
};

struct TopicSpec {
  const char* name;
  const dds_topic_descriptor_t* type;
  bool reliable;
  bool transient_local;
  int keep_last;  ///< history depth per instance; 0 = keep all
};

const TopicSpec& topicSpec(Topic topic);

/// Instances (boats, for the per-boat topics) a reader or writer holds at most.
inline constexpr int kMaxInstances = 1024;

/// Partitions (docs/dds-topics.md). A boat publishes and reads in its own partition only; the shore reads
/// every boat's; what the server tells everyone (catalog, its status, the fleet) is in the fleet partition.
std::string boatPartition(const std::string& boat_id);
inline constexpr const char* kEveryBoatPartition = "boat/*";
inline constexpr const char* kFleetPartition = "fleet";
/// The boat id of a boat partition name ("boat/<id>"); empty for any other name.
std::string boatOfPartition(const std::string& partition);

/// A new QoS object for the topic (the caller deletes it with dds_delete_qos).
dds_qos_t* createQos(const TopicSpec& spec);

}  // namespace rivermap::dds
