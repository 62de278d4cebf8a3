#pragma once
// Files appear whole or not at all: content goes to a temporary file beside the target, which is renamed over
// the target on commit(). A writer that throws or is destroyed before commit() leaves no half-written file.
#include <filesystem>
#include <fstream>
#include <string_view>

namespace rivermap::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return stream_; }
  /// Flushes, closes and renames into place; throws std::runtime_error naming the file on any I/O failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes `content` to `target` atomically.
void writeFileAtomically(const std::filesystem::path& target, std::string_view content);

/// Reads a whole file; throws InputError naming the file when it cannot be read.
std::string readFile(const std::filesystem::path& path);

}  // namespace rivermap::io
