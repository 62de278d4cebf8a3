#pragma once
// The server's writers into each boat's own partition ("boat/<id>"): corrections and tile chunks reach only
// the boat they are for (DDS Security grants a boat to read nothing else). Made on the boat's first request;
// a new writer waits briefly for the boat's reader to match, so that its first answer is not sent to nobody.
#include <dds/dds.h>

#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "shared/dds/participant.hpp"

namespace rivermap::service {

class BoatWriters {
 public:
  static constexpr std::size_t kMaxBoats = 1024;  ///< bounds the server's entities
  static constexpr double kMatchWait_s = 1.0;     ///< how long a new writer waits for the boat's reader

  explicit BoatWriters(dds::Participant& participant) : participant_(participant) {}

  /// The writer of `topic` into the boat's partition; 0 when kMaxBoats boats have writers already or DDS
  /// refused it (logged once). Thread-safe.
  dds_entity_t writerFor(dds::Topic topic, const std::string& boat_id);
  std::size_t boats() const;

 private:
  dds::Participant& participant_;
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, dds::Topic>, dds_entity_t> writers_;
  std::map<std::string, int> boats_;  ///< boat -> writers made for it
};

}  // namespace rivermap::service
