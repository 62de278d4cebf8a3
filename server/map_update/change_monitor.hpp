#pragma once
// The shore server's watch on its map (docs/service.md, "Map updates"): every verified answer's scan goes, as
// a copy, onto a bounded queue that one background thread feeds into the change evidence, so the request
// path only copies. The thread reads the points and the OctoMap tree of the map's tiles the first time a scan
// reaches them, and
// rewrites the list of pending and persistent changes (change_list_json) every write_period_s and on stop,
// and the evidence itself beside it (change_evidence_file: `<list>.evidence`), read again at the next start.
// A full queue drops the scan (counted): the evidence needs many scans, not every one. Given a MapUpdater,
// the thread also applies the persistent changes it finds at each write (a new map version) and from then on
// judges against that version.
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "server/map_update/change_evidence.hpp"
#include "server/map_update/map_change_writer.hpp"
#include "server/map_update/map_free_space.hpp"
#include "shared/map/tile_id.hpp"

namespace rivermap::io {
class FileLock;
}

namespace rivermap::map_update {

struct ChangeMonitorConfig {
  ChangeEvidenceConfig evidence;
  std::filesystem::path changes_file;  ///< the change list (JSON), and the evidence beside it; empty: in memory only
  std::size_t queue_capacity = 64;
  double write_period_s = 10.0;
  /// Additions only where the map's survey saw free space (the tiles' .bt trees, map_free_space).
  bool judge_additions_by_free_space = true;
  /// With a MapUpdater: the persistent changes are applied once no voxel has turned persistent for this
  /// long (and at stop), so that a change whose voxels turn persistent one scan after another goes into one
  /// map version, not one per period.
  double apply_after_quiet_s = 60.0;
};

struct ChangeMonitorStats {
  std::size_t offered = 0, used = 0, ignored = 0, dropped = 0;  ///< scans: given, voted, not used, queue full
  std::size_t tiles_read = 0;
  double observe_ms = 0.0;  ///< spent voting, in all (the background thread's CPU)
  std::size_t tracked_voxels = 0, pending = 0, persistent = 0;
  std::size_t changes_applied = 0;  ///< persistent changes written into new map versions
  long long map_version = 0;        ///< the version the evidence is of
  std::string last_ignored_reason;
  bool resumed = false;  ///< the evidence of an earlier run was read at start
};

/// Where the evidence of a change list is kept: `<list>.evidence`.
std::filesystem::path evidenceFileOf(const std::filesystem::path& changes_file);

/// What the monitor reads of a map tile: its points (map frame) and its OctoMap tree file.
struct MapTileFiles {
  std::vector<Eigen::Vector3f> points_map;
  std::filesystem::path bt_file;  ///< empty: none
};
/// The map's tile by id (empty for a tile the map does not have; may throw, e.g. a corrupt tile).
using TileFilesLoader = std::function<MapTileFiles(map::TileId)>;
/// Writes the map's next version with the persistent changes (writeMapUpdate) and serves it; may throw.
using MapUpdater = std::function<MapUpdateSummary(const std::vector<MapChange>& persistent)>;
/// Told the list each time the monitor writes it (on the monitor's thread; must not throw).
using ChangeListListener = std::function<void(const std::vector<MapChange>& changes, const ChangeMonitorStats& stats)>;

class ChangeMonitor {
 public:
  /// Reads the evidence an earlier run left beside the list (of the same map version; another version's is
  /// left alone, logged, and overwritten); throws InputError naming the file and field when it cannot be read,
  /// or naming the list when another monitor (another server) holds it (`<list>.lock`).
  /// `update_map` empty: changes are listed, never applied. `on_list`: also told the list at each write
  /// (with or without a changes file).
  ChangeMonitor(const ChangeMonitorConfig& config, double tile_size_m, long long map_version, TileFilesLoader load_tile,
                MapUpdater update_map = {}, ChangeListListener on_list = {});
  /// Stops the thread after the queued scans and writes the list a last time.
  ~ChangeMonitor();
  ChangeMonitor(const ChangeMonitor&) = delete;
  ChangeMonitor& operator=(const ChangeMonitor&) = delete;

  /// Queues a verified scan (sensor-frame points, the answered pose); false when the queue was full.
  bool offer(const std::string& boat_id, double stamp_s, const Eigen::Isometry3d& T_map_sensor,
             const std::vector<Eigen::Vector3d>& points_sensor);
  /// Waits until every queued scan has voted.
  void drain();
  ChangeMonitorStats stats() const;
  std::vector<MapChange> changes() const;

 private:
  struct Scan {
    std::string boat_id;
    double stamp_s = 0.0;
    Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
    std::vector<Eigen::Vector3f> points_sensor;
  };
  void run();
  void observe(const Scan& scan);
  void loadTilesAround(const Eigen::Vector3d& sensor_m);
  void writeList();
  void applyPersistent(bool stopping);
  void resume();

  ChangeMonitorConfig config_;
  std::unique_ptr<io::FileLock> list_lock_;  ///< one monitor per change list: two would overwrite each other's evidence
  double tile_size_m_;
  long long map_version_;
  TileFilesLoader load_tile_;
  MapUpdater update_map_;
  ChangeListListener on_list_;
  std::size_t persistent_voxels_ = 0;  ///< at the last look (the thread's alone)
  double persistent_since_s_ = 0.0;    ///< steady time that count was first seen
  MapFreeSpace free_space_;  // the thread's alone
  mutable std::mutex evidence_mutex_;  // evidence_ (never held with mutex_)
  ChangeEvidence evidence_;
  std::set<map::TileId> tiles_read_;

  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<Scan> queue_;
  std::vector<Scan> spare_;  ///< emptied scans whose buffers the next offers reuse
  bool busy_ = false, stop_ = false;
  ChangeMonitorStats stats_;
  std::thread thread_;  // last: starts once the rest is built
};

}  // namespace rivermap::map_update
