#pragma once
// What a Recorder reports: per stream what was written, dropped and why it stopped; for the folder what the
// budget holds and what it deleted.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rivermap::recording {

enum class StreamKind { kLidar, kNmea };

struct StreamStats {
  std::string name;
  StreamKind kind = StreamKind::kLidar;
  std::uint64_t records = 0;              ///< datagrams or lines written (into closed, open or discarded files)
  std::uint64_t bytes = 0;                ///< bytes written, file headers included
  std::uint64_t files_closed = 0;         ///< committed under their final names
  std::uint64_t discarded_files = 0;      ///< removed unfinished after an I/O error
  std::uint64_t discarded_records = 0;    ///< the records that were in them
  std::uint64_t dropped_over_budget = 0;  ///< not written: the budget could not be kept
  std::uint64_t dropped_stopped = 0;      ///< not written: the stream had stopped on an error
  std::uint64_t rejected = 0;             ///< not written: bad stamp, empty line, datagram too large for pcap
  std::string rejection;                  ///< the first rejection's reason
  bool stopped = false;
  std::string error;                      ///< why it stopped, naming the file (or the stream name)
  std::filesystem::path open_file;        ///< final name of the file being written; empty when none is open
  std::uint64_t open_file_bytes = 0;
};

struct BudgetStats {
  std::uint64_t budget_bytes = 0;
  std::uint64_t used_bytes = 0;    ///< closed and open recording files together
  std::uint64_t closed_files = 0, closed_bytes = 0;
  std::uint64_t earlier_files = 0;  ///< found at start: earlier runs' files, left-over temporaries included
  std::uint64_t deleted_files = 0, deleted_bytes = 0;
  std::uint64_t delete_errors = 0;
  std::string delete_error;  ///< the last one, naming the file
};

struct RecorderStats {
  std::vector<StreamStats> streams;  ///< LiDAR streams, then NMEA streams, each sorted by name
  BudgetStats budget;
  std::uint64_t errors = 0;  ///< stopped streams plus failed deletions
};

}  // namespace rivermap::recording
