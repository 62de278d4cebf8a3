#include "client/recording/nmea_file_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

#include "client/recording/recording_name.hpp"

namespace rivermap::recording {

namespace {

std::runtime_error failure(const std::filesystem::path& path, const char* what, int error) {
  return std::runtime_error(path.string() + ": " + what + " (" + std::strerror(error) + ")");
}

}  // namespace

NmeaFileWriter::NmeaFileWriter(std::filesystem::path path)
    : path_(std::move(path)), temporary_(temporaryPathOf(path_)) {
  file_ = std::fopen(temporary_.c_str(), "wb");
  if (!file_) throw failure(path_, "cannot create", errno);
}

NmeaFileWriter::~NmeaFileWriter() {
  if (file_) std::fclose(file_);
  if (committed_) return;
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void NmeaFileWriter::write(std::string_view text) {
  if (!file_) throw std::runtime_error(path_.string() + ": write after commit");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) throw failure(path_, "write failed", errno);
  bytes_ += text.size();
}

void NmeaFileWriter::commit() {
  if (!file_) throw std::runtime_error(path_.string() + ": already committed");
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int flush_error = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) throw failure(path_, "write failed on close", flushed ? errno : flush_error);
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error) throw std::runtime_error(path_.string() + ": cannot rename into place (" + error.message() + ")");
  committed_ = true;
}

}  // namespace rivermap::recording
