#pragma once
// Recording in service: the live client hands every datagram and NMEA line it receives to a Recorder, which
// writes one stream per sensor into rotating files (recording_name.hpp) that appear under their final names
// only when complete, within a disk budget over the folder (folder_budget.hpp). Any trip can then become a
// survey pass through rivermap-import: the pcap files per LiDAR, the .nmea files as the GNSS log.
//
// Errors: the constructor throws InputError for bad settings or an unusable folder; after that nothing throws.
// An I/O error (disk full, folder gone) stops only its stream, discards that stream's open file and is kept in
// stats() naming the file; records that the budget cannot hold are dropped and counted.
// Threads: not thread-safe. Call every method, stats() included, from one thread (or guard it yourself).
// Time: adding a record allocates nothing once its stream has started, but at a rotation, which opens, syncs
// (fsync) and renames a file: that may block for as long as the disk needs to take the last unsynced data.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "client/recording/folder_budget.hpp"
#include "client/recording/folder_lock.hpp"
#include "client/recording/recorder_settings.hpp"
#include "client/recording/recorder_stats.hpp"
#include "shared/velodyne/pcap_writer.hpp"

namespace rivermap::recording {

class LidarStream;
class NmeaStream;

class Recorder {
 public:
  explicit Recorder(RecorderSettings settings);
  /// Commits the open files, as close() does.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// A datagram of LiDAR `lidar` (a stream name: letters, digits, '_', '-'), received at `host_stamp_s` [UTC s].
  void addLidarPacket(const std::string& lidar, double host_stamp_s, const velodyne::UdpEndpoints& endpoints,
                      const std::uint8_t* data, std::size_t size) noexcept;
  /// An NMEA line of stream `stream`, with its line ending as received, at `host_stamp_s` [UTC s].
  void addNmea(const std::string& stream, double host_stamp_s, std::string_view line) noexcept;
  /// Commits every open file; a stream's next record starts a new file.
  void close() noexcept;
  RecorderStats stats() const;

 private:
  RecorderSettings settings_;
  FolderLock lock_;
  FolderBudget budget_;
  std::map<std::string, std::unique_ptr<LidarStream>, std::less<>> lidars_;
  std::map<std::string, std::unique_ptr<NmeaStream>, std::less<>> nmea_;
};

}  // namespace rivermap::recording
