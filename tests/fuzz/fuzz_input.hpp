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

}  // namespace rivermap::fuzz
