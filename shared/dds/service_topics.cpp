#include "shared/dds/service_topics.hpp"

#include "rivermap/map_changes.h"
#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"

namespace rivermap::dds {

const TopicSpec& topicSpec(Topic topic) {
  static const TopicSpec kSpecs[] = {
      {"rivermap/scan_upload", &rivermap_msg_ScanUpload_desc, true, false, 1},
      {"rivermap/correction", &rivermap_msg_Correction_desc, true, false, 4},
      {"rivermap/tile_catalog", &rivermap_msg_TileCatalog_desc, true, true, 1},
      {"rivermap/tile_request", &rivermap_msg_TileRequest_desc, true, false, 1},
      {"rivermap/tile_chunk", &rivermap_msg_TileChunk_desc, true, false, 0},
      {"rivermap/boat_status", &rivermap_msg_BoatStatus_desc, false, false, 1},
      {"rivermap/server_status", &rivermap_msg_ServerStatus_desc, true, true, 1},
      {"rivermap/fleet_status", &rivermap_msg_FleetEntry_desc, true, true, 1},
      {"rivermap/boat_pose", &rivermap_msg_BoatPose_desc, false, false, 1},
      {"rivermap/map_changes", &rivermap_msg_MapChangeList_desc, true, true, 1},
  };
  return kSpecs[static_cast<int>(topic)];
}

std::string boatPartition(const std::string& boat_id) { return "boat/" + boat_id; }

std::string boatOfPartition(const std::string& partition) {
  const std::string prefix = "boat/";
  if (partition.compare(0, prefix.size(), prefix) != 0) return {};
  const std::string id = partition.substr(prefix.size());
  return id.find_first_of("*?[]") == std::string::npos ? id : std::string();
}

dds_qos_t* createQos(const TopicSpec& spec) {
  dds_qos_t* qos = dds_create_qos();
  if (spec.reliable) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
  }
  dds_qset_durability(qos, spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  // Instances are bounded too: samples that name ever new boat ids cannot make a reader grow without end.
  if (spec.keep_last > 0) {
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, spec.keep_last);
    dds_qset_resource_limits(qos, DDS_LENGTH_UNLIMITED, kMaxInstances, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
    // Keep-all stays bounded: a boat that stops reading cannot make the server's memory grow without end.
    dds_qset_resource_limits(qos, 256, kMaxInstances, DDS_LENGTH_UNLIMITED);
  }
  return qos;
}

}  // namespace rivermap::dds
