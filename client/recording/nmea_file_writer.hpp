#pragma once
// NMEA text into a file that appears whole, as velodyne::PcapWriter does for pcap: written under
// temporaryPathOf(path), flushed to the disk (fsync) and renamed into place on commit(). A writer destroyed
// without commit(), or whose commit failed, removes its temporary file. Bytes are written as given.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string_view>

namespace rivermap::recording {

class NmeaFileWriter {
 public:
  /// Throws std::runtime_error naming the file when it cannot be created.
  explicit NmeaFileWriter(std::filesystem::path path);
  ~NmeaFileWriter();
  NmeaFileWriter(const NmeaFileWriter&) = delete;
  NmeaFileWriter& operator=(const NmeaFileWriter&) = delete;

  /// Throws std::runtime_error naming the file on a write failure.
  void write(std::string_view text);
  std::uint64_t bytes() const { return bytes_; }
  /// Flushes, syncs, closes and renames into place; throws std::runtime_error naming the file on failure.
  void commit();

 private:
  std::filesystem::path path_, temporary_;
  std::FILE* file_ = nullptr;
  std::uint64_t bytes_ = 0;
  bool committed_ = false;
};

}  // namespace rivermap::recording
