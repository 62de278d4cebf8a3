#include "shared/io/file_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "shared/core/input_error.hpp"

namespace rivermap::io {

namespace {

std::string ownerOf(int fd) {
  char text[32] = {0};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  const std::string pid = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
  return pid.find_first_not_of("0123456789") == std::string::npos && !pid.empty() ? "pid " + pid : "another process";
}

}  // namespace

FileLock::FileLock(const std::filesystem::path& lock_file, const std::string& what) {
  fd_ = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(lock_file.string() + ": cannot create the lock file of " + what + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string owner = ownerOf(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK) throw InputError(what + " is in use by " + owner + " (lock " + lock_file.string() + ")");
    throw InputError(lock_file.string() + ": cannot lock " + what + ": " + std::strerror(error));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid: a second writer's message only says "another process".
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

std::filesystem::path folderLockFile(const std::filesystem::path& folder) {
  const std::filesystem::path normal = std::filesystem::absolute(folder).lexically_normal();
  const std::filesystem::path named = normal.has_filename() ? normal : normal.parent_path();
  return named.string() + ".lock";
}

}  // namespace rivermap::io
