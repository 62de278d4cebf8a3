#pragma once
// The boat's copy of the base map: tiles received from the shore, reassembled from their chunks, checked
// against their SHA-256 and written atomically into a local folder (tiles/<stem>.pcd|.bt, like a map
// folder) with an index (held.json) of the versions held. What it holds is what the boat names in its
// tile requests, so the server sends only what is missing or changed.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "rivermap/tiles.h"
#include "shared/map/tile_id.hpp"

namespace rivermap::link {

struct TileCacheStats {
  std::size_t tiles_received = 0;   ///< tile versions completed (both files) since start
  std::size_t files_received = 0;
  std::size_t bytes_received = 0;   ///< chunk payload
  std::size_t chunks_received = 0;
  std::size_t rejected_files = 0;   ///< checksum mismatch after reassembly, or inconsistent chunks
  std::size_t up_to_date_replies = 0;
};

class TileCache {
 public:
  /// A chunk whose header claims a bigger file is refused before anything is allocated (a 50 m tile's PCD is
  /// about 1 MB; anyone on the domain could otherwise make the boat allocate 4 GiB with one chunk).
  static constexpr std::uint32_t kMaxFileBytes = 64u * 1024u * 1024u;
  /// Files being reassembled at once; a chunk of one more is refused until one completes or fails.
  static constexpr std::size_t kMaxInFlight = 64;

  /// Opens (or creates) the folder; held.json entries whose files are missing or fail their checksum are
  /// dropped (they will be fetched again). Throws InputError for an unreadable held.json.
  explicit TileCache(std::filesystem::path folder);

  /// Feeds one chunk; a file is written when its last chunk arrives and its checksum holds.
  void accept(const rivermap_msg_TileChunk& chunk);

  const std::map<map::TileId, std::uint32_t>& held() const { return held_; }
  const TileCacheStats& stats() const { return stats_; }
  const std::filesystem::path& folder() const { return folder_; }
  std::vector<std::string> takeErrors();  ///< reasons of rejected files since the last call

 private:
  struct Assembly {
    std::uint32_t version = 0, chunk_count = 0, total_bytes = 0, received = 0;
    std::string sha256;
    std::vector<std::uint8_t> bytes;
    std::vector<bool> have;
  };
  struct HeldTile {
    std::uint32_t version = 0;
    std::string pcd_sha256, bt_sha256;
  };
  void writeIndex() const;
  std::string headerProblem(const rivermap_msg_TileChunk& chunk, bool in_flight) const;
  std::filesystem::path filePath(map::TileId id, rivermap_msg_TileFile file) const;

  std::filesystem::path folder_;
  std::map<map::TileId, std::uint32_t> held_;
  std::map<map::TileId, HeldTile> files_;                                ///< checksums of held tiles
  std::map<std::pair<map::TileId, int>, Assembly> assembling_;           ///< by tile and file kind
  std::map<map::TileId, std::pair<std::uint32_t, int>> completed_files_;  ///< version, files done (bit mask)
  std::map<map::TileId, HeldTile> pending_;                              ///< checksums of a version in flight
  TileCacheStats stats_;
  std::vector<std::string> errors_;
};

}  // namespace rivermap::link
