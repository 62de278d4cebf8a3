#include "client/recording/recorder.hpp"

#include <cmath>
#include <exception>

#include "client/recording/lidar_stream.hpp"
#include "client/recording/nmea_stream.hpp"
#include "client/recording/recording_name.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::recording {

namespace {

const RecorderSettings& validated(const RecorderSettings& settings) {
  if (settings.budget_bytes == 0) throw InputError("recording budget_bytes 0: must be positive");
  if (!(std::isfinite(settings.rotate_after_s) && settings.rotate_after_s > 0.0))
    throw InputError("recording rotate_after_s " + std::to_string(settings.rotate_after_s) +
                     ": must be a positive number of seconds");
  if (settings.rotate_after_bytes == 0) throw InputError("recording rotate_after_bytes 0: must be positive");
  return settings;
}

/// The stream of that name, started on its first record; a name that cannot be a file name gives a stopped
/// stream, so its records are counted as dropped. Null only when memory ran out (that record is lost).
template <class Stream>
Stream* streamOf(std::map<std::string, std::unique_ptr<Stream>, std::less<>>& streams, const std::string& name,
                 const RecorderSettings& settings, FolderBudget& budget) noexcept {
  const auto found = streams.find(name);
  if (found != streams.end()) return found->second.get();
  try {
    auto stream = std::make_unique<Stream>(name, settings, budget);
    if (!isValidStreamName(name))
      stream->stop(("stream name '" + name + "': use 1 to 64 letters, digits, '_' or '-'").c_str());
    return streams.emplace(name, std::move(stream)).first->second.get();
  } catch (const std::exception&) {
    return nullptr;
  }
}

}  // namespace

Recorder::Recorder(RecorderSettings settings)
    : settings_(validated(settings)), lock_(settings_.folder), budget_(settings_.budget_bytes, settings_.folder) {}

Recorder::~Recorder() { close(); }

void Recorder::addLidarPacket(const std::string& lidar, double host_stamp_s, const velodyne::UdpEndpoints& endpoints,
                              const std::uint8_t* data, std::size_t size) noexcept {
  if (LidarStream* stream = streamOf(lidars_, lidar, settings_, budget_))
    stream->add(host_stamp_s, endpoints, data, size);
}

void Recorder::addNmea(const std::string& stream, double host_stamp_s, std::string_view line) noexcept {
  if (NmeaStream* found = streamOf(nmea_, stream, settings_, budget_)) found->add(host_stamp_s, line);
}

void Recorder::close() noexcept {
  for (auto& [name, stream] : lidars_) stream->close();
  for (auto& [name, stream] : nmea_) stream->close();
}

RecorderStats Recorder::stats() const {
  RecorderStats stats;
  for (const auto& [name, stream] : lidars_) stats.streams.push_back(stream->stats());
  for (const auto& [name, stream] : nmea_) stats.streams.push_back(stream->stats());
  stats.budget = budget_.stats();
  for (const StreamStats& stream : stats.streams) stats.errors += stream.stopped ? 1 : 0;
  stats.errors += stats.budget.delete_errors;
  return stats;
}

}  // namespace rivermap::recording
