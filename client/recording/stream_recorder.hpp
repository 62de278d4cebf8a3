#pragma once
// One stream's files: when to start a new one (rotation by stream time or size), the budget before each record,
// the commit that makes a file appear under its final name, and what an I/O error does (the stream stops, its
// open file is discarded, the error names the file). LidarStream and NmeaStream add the writing. Nothing here
// throws: failures are counted and kept in stats().
#include <cstdint>
#include <filesystem>
#include <string>

#include "client/recording/folder_budget.hpp"
#include "client/recording/recorder_settings.hpp"
#include "client/recording/recorder_stats.hpp"

namespace rivermap::recording {

class StreamRecorder {
 public:
  StreamRecorder(StreamKind kind, std::string name, const RecorderSettings& settings, FolderBudget& budget);
  virtual ~StreamRecorder() = default;
  StreamRecorder(const StreamRecorder&) = delete;
  StreamRecorder& operator=(const StreamRecorder&) = delete;

  /// Commits the open file, if any; the stream's next record starts a new one.
  void close() noexcept;
  /// Stops the stream for good; its open file, if any, is discarded.
  void stop(const char* why) noexcept { fail(why, false); }
  const StreamStats& stats() const { return stats_; }

 protected:
  /// Before a record of `record_bytes` stamped `stamp_s` [UTC s]: rotates when due, keeps the budget and opens
  /// a file when none is open. False when the record must not be written (counted).
  bool beginRecord(double stamp_s, std::uint64_t record_bytes) noexcept;
  /// After the record was written.
  void endRecord(std::uint64_t record_bytes) noexcept;
  /// Not written, for `why` (counted; the first reason kept).
  void reject(const char* why) noexcept;
  /// An I/O error: the stream stops and its open file is discarded; `record_lost` counts the record in hand.
  void fail(const char* message, bool record_lost) noexcept;

 private:
  virtual void openWriter(const std::filesystem::path& path) = 0;  ///< throws std::runtime_error naming the file
  virtual void commitWriter() = 0;                                   ///< throws std::runtime_error naming the file
  virtual void dropWriter() noexcept = 0;
  virtual std::uint64_t headerBytes() const = 0;

  bool rotationDue(double stamp_s, std::uint64_t record_bytes) const;
  bool openFile(double stamp_s) noexcept;
  void discardOpenFile() noexcept;
  std::filesystem::path freePath(std::int64_t start_utc_s, unsigned& sequence) const;

  const RecorderSettings& settings_;
  FolderBudget& budget_;
  StreamStats stats_;  // its open_file is the open file's final name
  bool open_ = false;
  double file_start_s_ = 0.0;
  std::int64_t file_start_utc_s_ = 0;
  unsigned file_sequence_ = 0;
  std::uint64_t file_records_ = 0;
};

}  // namespace rivermap::recording
