#pragma once
// What a Recorder is told: where to write, how much of the disk it may hold, and when a stream starts a new file.
#include <cstdint>
#include <filesystem>

namespace rivermap::recording {

struct RecorderSettings {
  std::filesystem::path folder;  ///< created when missing; one recorder per folder (a lock file enforces it)

  // Disk budget: the apparent sizes of all recording files in the folder (closed, open, and those of earlier
  // runs), not the blocks the file system uses for them.
  std::uint64_t budget_bytes = 20ull << 30;  ///< 20 GiB

  // Rotation: a stream starts a new file at whichever comes first.
  double rotate_after_s = 300.0;                  ///< stream time (host stamps) since the file's first record
  std::uint64_t rotate_after_bytes = 512ull << 20;  ///< 512 MiB; a file never grows past it (but by one record)
};

}  // namespace rivermap::recording
