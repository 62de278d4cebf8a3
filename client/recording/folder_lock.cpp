#include "client/recording/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "shared/core/input_error.hpp"

namespace rivermap::recording {

FolderLock::FolderLock(const std::filesystem::path& folder) {
  const std::string name = "recording folder " + folder.string();
  if (folder.empty()) throw InputError("recording folder: not set");
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw InputError(name + ": cannot create (" + error.message() + ")");
  if (!std::filesystem::is_directory(folder, error)) throw InputError(name + ": not a directory");
  const std::filesystem::path lock = folder / kLockFileName;
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(name + ": not writable (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    ::close(fd_);
    throw InputError(name + ": " + (why == EWOULDBLOCK ? std::string("in use by another recorder")
                                                       : std::string("cannot lock (") + std::strerror(why) + ")"));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays, empty, for the next recorder
}

}  // namespace rivermap::recording
