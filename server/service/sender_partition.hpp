#pragma once
// Which partition a received sample was published in, from the reader's data on its matched writer. The
// server compares it with the boat_id inside the sample (defence in depth: DDS Security already lets a boat
// publish only into its own partition, but a sample that claims another boat is dropped and counted).
#include <dds/dds.h>

#include <map>
#include <string>

namespace rivermap::service {

class SenderPartitions {
 public:
  static constexpr std::size_t kMaxCached = 4096;

  explicit SenderPartitions(dds_entity_t reader) : reader_(reader) {}

  /// The writer's first partition ("boat/<id>"); empty when the writer is gone or published in none.
  const std::string& partitionOf(const dds_sample_info_t& info);

 private:
  dds_entity_t reader_;
  std::map<dds_instance_handle_t, std::string> partitions_;
};

}  // namespace rivermap::service
