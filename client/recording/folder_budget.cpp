#include "client/recording/folder_budget.hpp"

#include <system_error>
#include <tuple>

#include "client/recording/recording_name.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::recording {

bool ClosedFile::operator<(const ClosedFile& other) const {
  return std::tie(start_utc_s, sequence, path) < std::tie(other.start_utc_s, other.sequence, other.path);
}

FolderBudget::FolderBudget(std::uint64_t budget_bytes, const std::filesystem::path& folder)
    : budget_bytes_(budget_bytes) {
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const auto name = parseRecordingName(it->path().filename().string());
    std::error_code file_error;
    if (!name || !it->is_regular_file(file_error)) continue;
    const std::uint64_t bytes = it->file_size(file_error);
    if (file_error) continue;  // gone since it was listed
    used_bytes_ += bytes;
    addClosed({it->path(), bytes, name->start_utc_s, name->sequence});
    ++stats_.earlier_files;
  }
  if (error) throw InputError("recording folder " + folder.string() + ": cannot list (" + error.message() + ")");
}

void FolderBudget::addClosed(ClosedFile file) {
  const std::uint64_t bytes = file.bytes;
  if (!closed_.insert(std::move(file)).second) return;
  ++stats_.closed_files;
  stats_.closed_bytes += bytes;
}

BudgetStats FolderBudget::stats() const {
  BudgetStats stats = stats_;
  stats.budget_bytes = budget_bytes_;
  stats.used_bytes = used_bytes_;
  return stats;
}

void FolderBudget::deleteOldest() noexcept {
  const auto oldest = closed_.begin();
  std::error_code error;
  std::filesystem::remove(oldest->path, error);  // a file already gone (removed by hand) counts as freed
  if (error) {
    // It stays on disk and in used_bytes_, but is not tried again: the budget then drops new data instead.
    ++stats_.delete_errors;
    try {
      stats_.delete_error = oldest->path.string() + ": cannot delete (" + error.message() + ")";
    } catch (...) {  // out of memory for the message: the count says enough
    }
  } else {
    used_bytes_ -= oldest->bytes;
    ++stats_.deleted_files;
    stats_.deleted_bytes += oldest->bytes;
  }
  --stats_.closed_files;
  stats_.closed_bytes -= oldest->bytes;
  closed_.erase(oldest);
}

}  // namespace rivermap::recording
