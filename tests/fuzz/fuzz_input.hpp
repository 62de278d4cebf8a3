#pragma once
// Helpers of the fuzz harnesses: the fuzzer's bytes as a file the readers can open by path (an anonymous memory
// file, named through /proc/self/fd: nothing touches the disk), and the rule every harness applies: a reader
// may refuse its input only with InputError; any other exception escapes and the fuzzer reports it.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace rivermap::fuzz {

class MemoryFile {
 public:
  MemoryFile(const std::uint8_t* data, std::size_t size) : fd_(::memfd_create("rivermap-fuzz", 0)) {
    for (std::size_t written = 0; fd_ >= 0 && written < size;) {
      const ssize_t n = ::write(fd_, data + written, size - written);
      if (n <= 0) break;
      written += static_cast<std::size_t>(n);
    }
  }
  ~MemoryFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  MemoryFile(const MemoryFile&) = delete;
  MemoryFile& operator=(const MemoryFile&) = delete;

  std::filesystem::path path() const { return "/proc/self/fd/" + std::to_string(fd_); }

 private:
  int fd_;
};

/// The damage an input does to a valid file: its first 4 bytes (little-endian) give the length to cut `bytes`
/// to, modulo its size + 1 (0xFFFFFFFF keeps it whole), then (offset: 2 bytes, value: 1 byte) patches.
inline void cutAndPatch(std::string& bytes, const std::uint8_t* data, std::size_t size) {
  if (size < 4) return;
  const std::uint32_t cut = data[0] | (static_cast<std::uint32_t>(data[1]) << 8) | (static_cast<std::uint32_t>(data[2]) << 16) |
                            (static_cast<std::uint32_t>(data[3]) << 24);
  if (cut != 0xFFFFFFFFu) bytes.resize(cut % (bytes.size() + 1));
  for (std::size_t i = 4; i + 3 <= size; i += 3) {
    const std::size_t offset = data[i] | (static_cast<std::size_t>(data[i + 1]) << 8);
    if (offset < bytes.size()) bytes[offset] = static_cast<char>(data[i + 2]);
  }
}

}  // namespace rivermap::fuzz
