#pragma once
// A folder replaced whole or not at all: the new content is written into a staging folder beside the target
// (<target>.partial-<pid>), which is then exchanged with the target in a single rename (renameat2
// RENAME_EXCHANGE). An error or a kill before that leaves the target as it was; the staging folder (holding
// the old content after the exchange) is removed when its owner goes.
#include <filesystem>

namespace rivermap::io {

class StagingFolder {
 public:
  /// Empties and creates `<target>.partial-<pid>`.
  explicit StagingFolder(const std::filesystem::path& target);
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

  /// Puts the staged content in `target`'s place (renamed there when `target` does not exist yet); the old
  /// content is in path() afterwards and goes with this object. Throws only before the new content is in place.
  void replace(const std::filesystem::path& target);

 private:
  std::filesystem::path path_;
};

/// A file of `from` linked (or, across filesystems, copied) to `to`: unchanged files of a staged folder cost
/// nothing to carry over.
void linkOrCopyFile(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace rivermap::io
