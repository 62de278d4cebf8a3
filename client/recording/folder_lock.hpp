#pragma once
// The recording folder, made ready and held: created when missing, proven writable by creating a lock file in
// it, and locked (flock) so that a second recorder on the same folder, in this process or another, fails at
// once instead of deleting the first one's files under its budget.
#include <filesystem>

namespace rivermap::recording {

class FolderLock {
 public:
  /// Throws InputError naming the folder when it cannot be created, is not writable or is held by another recorder.
  explicit FolderLock(const std::filesystem::path& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  static constexpr const char* kLockFileName = ".recorder.lock";

 private:
  int fd_ = -1;
};

}  // namespace rivermap::recording
