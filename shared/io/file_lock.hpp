#pragma once
// An exclusive advisory lock (flock) on a lock file, held for the object's life: one writer of a map folder
// at a time (rivermap-map build, a server's map update), one server per change list. The lock file holds the
// owner's pid for the message a second one gets; it stays behind (an unlocked file locks nothing). Local
// filesystems only: flock does not reach across NFS.
#include <filesystem>
#include <string>

namespace rivermap::io {

class FileLock {
 public:
  /// Locks `lock_file` (created if missing) without waiting. Throws InputError naming it, `what` it guards and
  /// the pid that holds it when another open file holds the lock, or when it cannot be created.
  FileLock(const std::filesystem::path& lock_file, const std::string& what);
  ~FileLock();
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

/// The lock file of a folder a writer replaces whole: beside it, "<folder>.lock" (the folder itself is exchanged).
std::filesystem::path folderLockFile(const std::filesystem::path& folder);

}  // namespace rivermap::io
