#include "server/service/boat_writers.hpp"

#include <chrono>
#include <cstdio>
#include <exception>
#include <thread>

namespace rivermap::service {

namespace {

void waitForReader(dds_entity_t writer, double wait_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  dds_publication_matched_status_t matched{};
  while (std::chrono::steady_clock::now() < deadline) {
    if (dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK && matched.current_count > 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

dds_entity_t BoatWriters::writerFor(dds::Topic topic, const std::string& boat_id) {
  dds_entity_t writer = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_pair(boat_id, topic);
    const auto found = writers_.find(key);
    if (found != writers_.end()) return found->second;
    if (boats_.count(boat_id) == 0 && boats_.size() >= kMaxBoats) return 0;
    try {
      writer = participant_.createWriter(topic, dds::boatPartition(boat_id));
    } catch (const std::exception& error) {
      std::fprintf(stderr, "rivermap-server: no writer for boat %s: %s\n", boat_id.c_str(), error.what());
    }
    writers_.emplace(key, writer);  // also a failure: it is not retried for every sample
    ++boats_[boat_id];
  }
  // Outside the lock: a boat whose reader is slow to match (a long link, a handshake) holds up no other boat.
  if (writer > 0) waitForReader(writer, kMatchWait_s);
  return writer;
}

std::size_t BoatWriters::boats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return boats_.size();
}

}  // namespace rivermap::service
