#include "shared/io/folder_exchange.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rivermap::io {

namespace fs = std::filesystem;

StagingFolder::StagingFolder(const fs::path& target) : path_(target.string() + ".partial-" + std::to_string(::getpid())) {
  fs::remove_all(path_);
  fs::create_directories(path_);
}

StagingFolder::~StagingFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

// Swaps the two folders in one step where the filesystem can (Linux renameat2); otherwise two renames with a
// moment in between where `target` does not exist.
void StagingFolder::replace(const fs::path& target) {
  if (!fs::exists(target)) {
    fs::rename(path_, target);
    return;
  }
  if (::renameat2(AT_FDCWD, path_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) return;
  if (errno != EINVAL && errno != ENOSYS)
    throw std::runtime_error("cannot exchange " + path_.string() + " and " + target.string() + ": " + std::strerror(errno));
  const fs::path aside = target.string() + ".old-" + std::to_string(::getpid());
  fs::rename(target, aside);
  fs::rename(path_, target);
  std::error_code ignored;  // the new content is in place: the old one goes, whatever happens to it
  fs::remove_all(aside, ignored);
}

void linkOrCopyFile(const fs::path& from, const fs::path& to) {
  std::error_code linked;
  fs::create_hard_link(from, to, linked);
  if (linked) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

}  // namespace rivermap::io
