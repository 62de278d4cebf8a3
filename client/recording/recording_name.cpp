#include "client/recording/recording_name.hpp"

#include <unistd.h>

#include <ctime>
#include <regex>

namespace rivermap::recording {

namespace {

constexpr std::size_t kMaxStreamNameChars = 64;

bool isStreamChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

/// The seconds of "20240402T010000Z"; nothing for a date that does not exist (20241302T...).
std::optional<std::int64_t> parseCompactUtc(const std::string& text) {
  std::tm tm{};
  tm.tm_year = std::stoi(text.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(text.substr(4, 2)) - 1;
  tm.tm_mday = std::stoi(text.substr(6, 2));
  tm.tm_hour = std::stoi(text.substr(9, 2));
  tm.tm_min = std::stoi(text.substr(11, 2));
  tm.tm_sec = std::stoi(text.substr(13, 2));
  const std::int64_t seconds = ::timegm(&tm);
  if (compactUtc(seconds) != text) return std::nullopt;  // timegm normalizes what does not exist
  return seconds;
}

}  // namespace

bool isValidStreamName(std::string_view name) {
  if (name.empty() || name.size() > kMaxStreamNameChars) return false;
  for (const char c : name)
    if (!isStreamChar(c)) return false;
  return true;
}

std::string recordingFileName(const RecordingName& name) {
  std::string file = name.stream + "-" + compactUtc(name.start_utc_s);
  if (name.sequence > 0) file += "-" + std::to_string(name.sequence);
  return file + "." + name.extension;
}

std::optional<RecordingName> parseRecordingName(const std::string& file_name) {
  static const std::regex pattern(R"(^([A-Za-z0-9_-]+)-(\d{8}T\d{6}Z)(?:-(\d{1,6}))?\.(pcap|nmea)(\.tmp-\d+)?$)");
  std::smatch match;
  if (!std::regex_match(file_name, match, pattern) || match[1].length() > std::ptrdiff_t(kMaxStreamNameChars))
    return std::nullopt;
  const auto start_utc_s = parseCompactUtc(match[2].str());
  if (!start_utc_s) return std::nullopt;
  RecordingName name;
  name.stream = match[1].str();
  name.start_utc_s = *start_utc_s;
  name.sequence = match[3].matched ? static_cast<unsigned>(std::stoul(match[3].str())) : 0u;
  name.extension = match[4].str();
  name.temporary = match[5].matched;
  return name;
}

std::filesystem::path temporaryPathOf(const std::filesystem::path& final_path) {
  return final_path.string() + ".tmp-" + std::to_string(::getpid());
}

std::string compactUtc(std::int64_t utc_s) {
  const std::time_t seconds = static_cast<std::time_t>(utc_s);
  std::tm tm{};
  ::gmtime_r(&seconds, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y%m%dT%H%M%SZ", &tm);
  return text;
}

}  // namespace rivermap::recording
