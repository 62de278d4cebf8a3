#include "client/recording/stream_recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>
#include <system_error>

#include "client/recording/recording_name.hpp"

namespace rivermap::recording {

namespace {

constexpr double kLastPcapStamp_s = 4294967296.0;  // pcap record stamps are unsigned 32-bit seconds
constexpr double kClockStepBack_s = 1.0;           // a host clock stepped back further starts a new file
constexpr unsigned kMaxSequence = 999999;          // as many as recording_name.cpp parses

/// Makes a rename durable across a power cut; a failure here does not make the file incomplete, so it is ignored.
void syncFolder(const std::filesystem::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool taken(const std::filesystem::path& path) {
  std::error_code ignored;  // an unreadable folder shows when the file is created
  return std::filesystem::exists(path, ignored);
}

}  // namespace

StreamRecorder::StreamRecorder(StreamKind kind, std::string name, const RecorderSettings& settings,
                               FolderBudget& budget)
    : settings_(settings), budget_(budget) {
  stats_.name = std::move(name);
  stats_.kind = kind;
}

bool StreamRecorder::beginRecord(double stamp_s, std::uint64_t record_bytes) noexcept {
  if (!(stamp_s >= 0.0 && stamp_s < kLastPcapStamp_s)) {  // NaN included
    reject("host stamp outside 1970-01-01 .. 2106-02-07");
    return false;
  }
  if (open_ && !stats_.stopped && rotationDue(stamp_s, record_bytes)) close();
  if (stats_.stopped) {
    ++stats_.dropped_stopped;
    return false;
  }
  if (!budget_.makeRoom(record_bytes + (open_ ? 0 : headerBytes()))) {
    ++stats_.dropped_over_budget;
    return false;
  }
  if (open_ || openFile(stamp_s)) return true;
  ++stats_.dropped_stopped;
  return false;
}

void StreamRecorder::endRecord(std::uint64_t record_bytes) noexcept {
  ++file_records_;
  stats_.open_file_bytes += record_bytes;
  ++stats_.records;
  stats_.bytes += record_bytes;
  budget_.charge(record_bytes);
}

void StreamRecorder::reject(const char* why) noexcept {
  ++stats_.rejected;
  if (!stats_.rejection.empty()) return;
  try {
    stats_.rejection = why;
  } catch (...) {  // out of memory for the reason: the count says enough
  }
}

bool StreamRecorder::rotationDue(double stamp_s, std::uint64_t record_bytes) const {
  if (file_records_ == 0) return false;  // a record larger than a whole file still gets one
  const double age_s = stamp_s - file_start_s_;
  // A clock stepped back (NTP, or GNSS time arriving) would keep this file open until it caught up again.
  return age_s >= settings_.rotate_after_s || age_s < -kClockStepBack_s ||
         stats_.open_file_bytes + record_bytes > settings_.rotate_after_bytes;
}

bool StreamRecorder::openFile(double stamp_s) noexcept {
  try {
    const auto start_utc_s = static_cast<std::int64_t>(std::floor(stamp_s));
    unsigned sequence = 0;
    std::filesystem::path path = freePath(start_utc_s, sequence);
    openWriter(path);
    stats_.open_file = std::move(path);
    file_start_utc_s_ = start_utc_s;
    file_sequence_ = sequence;
  } catch (const std::exception& error) {
    fail(error.what(), false);
    return false;
  }
  open_ = true;
  file_start_s_ = stamp_s;
  file_records_ = 0;
  stats_.open_file_bytes = headerBytes();
  stats_.bytes += headerBytes();
  budget_.charge(headerBytes());
  return true;
}

std::filesystem::path StreamRecorder::freePath(std::int64_t start_utc_s, unsigned& sequence) const {
  RecordingName name{stats_.name, start_utc_s, 0, stats_.kind == StreamKind::kLidar ? "pcap" : "nmea", false};
  for (; name.sequence <= kMaxSequence; ++name.sequence) {
    std::filesystem::path path = settings_.folder / recordingFileName(name);
    if (taken(path) || taken(temporaryPathOf(path))) continue;
    sequence = name.sequence;
    return path;
  }
  throw std::runtime_error((settings_.folder / recordingFileName(name)).string() + ": no free name left");
}

void StreamRecorder::close() noexcept {
  if (!open_) return;
  try {
    commitWriter();
    open_ = false;
    syncFolder(settings_.folder);
    ++stats_.files_closed;
    budget_.addClosed({stats_.open_file, stats_.open_file_bytes, file_start_utc_s_, file_sequence_});
  } catch (const std::exception& error) {
    fail(error.what(), false);
    return;
  }
  stats_.open_file.clear();
  stats_.open_file_bytes = 0;
}

void StreamRecorder::fail(const char* message, bool record_lost) noexcept {
  dropWriter();
  if (open_) discardOpenFile();
  if (record_lost) ++stats_.dropped_stopped;
  stats_.stopped = true;
  try {
    if (stats_.error.empty()) stats_.error = message;
  } catch (...) {  // out of memory for the message: stopped says enough
  }
}

void StreamRecorder::discardOpenFile() noexcept {
  try {  // a failed commit may leave the temporary file behind: it is incomplete, remove it
    std::error_code ignored;
    std::filesystem::remove(temporaryPathOf(stats_.open_file), ignored);
  } catch (...) {  // out of memory for the name: the next start counts it as an earlier run's file
  }
  budget_.refund(stats_.open_file_bytes);
  ++stats_.discarded_files;
  stats_.discarded_records += file_records_;
  open_ = false;
  stats_.open_file.clear();
  stats_.open_file_bytes = 0;
}

}  // namespace rivermap::recording
