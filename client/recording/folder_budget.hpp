#pragma once
// The disk budget over a recording folder: the bytes of every recording file in it, closed or being written.
// When a record would take the folder past the budget, the oldest closed files are deleted first (by the UTC
// start in their names, across all streams; earlier runs' files and their left-over temporaries included);
// a file being written never is. Files that are not a recording's (recording_name.hpp) are neither counted nor
// touched.
#include <cstdint>
#include <filesystem>
#include <set>

#include "client/recording/recorder_stats.hpp"

namespace rivermap::recording {

struct ClosedFile {
  std::filesystem::path path;
  std::uint64_t bytes = 0;
  std::int64_t start_utc_s = 0;
  unsigned sequence = 0;
  bool operator<(const ClosedFile& other) const;  ///< the older first
};

class FolderBudget {
 public:
  /// Counts the recording files already in `folder`; throws InputError naming the folder when it cannot be read.
  FolderBudget(std::uint64_t budget_bytes, const std::filesystem::path& folder);

  /// Bytes written to a file being written, or gone with one that was discarded.
  void charge(std::uint64_t bytes) { used_bytes_ += bytes; }
  void refund(std::uint64_t bytes) { used_bytes_ -= bytes < used_bytes_ ? bytes : used_bytes_; }
  /// A committed file, whose bytes were charged while it was written; from now on it may be deleted.
  void addClosed(ClosedFile file);
  /// Deletes the oldest closed files until `bytes` more fit; false when they do not fit even then.
  bool makeRoom(std::uint64_t bytes) noexcept {
    while (used_bytes_ + bytes > budget_bytes_ && !closed_.empty()) deleteOldest();
    return used_bytes_ + bytes <= budget_bytes_;
  }
  BudgetStats stats() const;

 private:
  void deleteOldest() noexcept;

  std::uint64_t budget_bytes_ = 0, used_bytes_ = 0;
  std::set<ClosedFile> closed_;
  BudgetStats stats_;
};

}  // namespace rivermap::recording
