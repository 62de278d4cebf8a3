#include "server/service/sender_partition.hpp"

namespace rivermap::service {

namespace {

std::string firstPartition(dds_entity_t reader, dds_instance_handle_t publication) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, publication);
  if (endpoint == nullptr) return {};
  std::string partition;
  uint32_t count = 0;
  char** names = nullptr;
  if (endpoint->qos != nullptr && dds_qget_partition(endpoint->qos, &count, &names)) {
    if (count > 0) partition = names[0];
    for (uint32_t i = 0; i < count; ++i) dds_free(names[i]);
    dds_free(names);
  }
  dds_builtintopic_free_endpoint(endpoint);
  return partition;
}

}  // namespace

const std::string& SenderPartitions::partitionOf(const dds_sample_info_t& info) {
  const auto found = partitions_.find(info.publication_handle);
  if (found != partitions_.end()) return found->second;
  static const std::string kUnknown;
  std::string partition = firstPartition(reader_, info.publication_handle);
  if (partition.empty()) return kUnknown;  // not cached: the writer's data may be there next time
  if (partitions_.size() >= kMaxCached) partitions_.clear();  // writers come and go; start over, bounded
  return partitions_.emplace(info.publication_handle, std::move(partition)).first->second;
}

}  // namespace rivermap::service
