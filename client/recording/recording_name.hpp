#pragma once
// File names of a recording: <stream>-<UTC start>[-<n>].<extension>, e.g. vlp32c-20240402T010000Z.pcap, with
// n > 0 only when that name is taken (a file of the same stream started within the same second). A file is
// written as <name>.tmp-<pid>, the convention of velodyne::PcapWriter and io::AtomicFile, and renamed to <name>
// when complete, so a reader that globs *.pcap or *.nmea never sees a file being written.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rivermap::recording {

struct RecordingName {
  std::string stream;
  std::int64_t start_utc_s = 0;  ///< whole UTC seconds since the epoch
  unsigned sequence = 0;
  std::string extension;   ///< "pcap" or "nmea"
  bool temporary = false;  ///< a <name>.tmp-<pid>: incomplete (being written, or left by a crash)
};

/// Letters, digits, '_' and '-', 1 to 64 of them: safe in a file name and in rivermap-import's --lidar.
bool isValidStreamName(std::string_view name);

/// The final file name (never the temporary one).
std::string recordingFileName(const RecordingName& name);

/// The name's parts, or nothing for a file that is not a recording's.
std::optional<RecordingName> parseRecordingName(const std::string& file_name);

/// Where a file is written before it is renamed to `final_path`.
std::filesystem::path temporaryPathOf(const std::filesystem::path& final_path);

/// "20240402T010000Z" (ISO 8601 basic format, UTC).
std::string compactUtc(std::int64_t utc_s);

}  // namespace rivermap::recording
