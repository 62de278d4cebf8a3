#include "server/map_update/change_monitor.hpp"

#include <cmath>
#include <cstdio>

#include "server/map_update/change_evidence_file.hpp"
#include "server/map_update/change_list_json.hpp"
#include "shared/core/clocks.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/file_lock.hpp"

namespace rivermap::map_update {

ChangeMonitor::ChangeMonitor(const ChangeMonitorConfig& config, double tile_size_m, long long map_version,
                             TileFilesLoader load_tile, MapUpdater update_map, ChangeListListener on_list)
    : config_(config), tile_size_m_(tile_size_m), map_version_(map_version), load_tile_(std::move(load_tile)),
      update_map_(std::move(update_map)), on_list_(std::move(on_list)), free_space_(tile_size_m), evidence_(config.evidence) {
  stats_.map_version = map_version;
  if (!config_.changes_file.empty())
    list_lock_ = std::make_unique<io::FileLock>(config_.changes_file.string() + ".lock", "the map change list " + config_.changes_file.string());
  if (config_.judge_additions_by_free_space)
    evidence_.setSeenFree([this](const Eigen::Vector3d& p_map) { return free_space_.seenFree(p_map); });
  resume();
  thread_ = std::thread([this] { run(); });
}

std::filesystem::path evidenceFileOf(const std::filesystem::path& changes_file) {
  return changes_file.string() + ".evidence";
}

void ChangeMonitor::resume() {
  if (config_.changes_file.empty()) return;
  const auto file = evidenceFileOf(config_.changes_file);
  if (!std::filesystem::exists(file)) return;
  stats_.resumed = ChangeEvidenceFile::decode(io::readFile(file), file.string(), map_version_, evidence_);
  if (!stats_.resumed)
    std::fprintf(stderr, "map changes: %s is the evidence of another map version: begun anew\n", file.string().c_str());
  stats_.tracked_voxels = evidence_.trackedVoxels();
}

ChangeMonitor::~ChangeMonitor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool ChangeMonitor::offer(const std::string& boat_id, double stamp_s, const Eigen::Isometry3d& T_map_sensor,
                          const std::vector<Eigen::Vector3d>& points_sensor) {
  std::unique_lock<std::mutex> lock(mutex_);
  ++stats_.offered;
  if (queue_.size() >= config_.queue_capacity) {
    ++stats_.dropped;
    return false;
  }
  Scan scan;
  if (!spare_.empty()) scan = std::move(spare_.back()), spare_.pop_back();
  scan.boat_id = boat_id;
  scan.stamp_s = stamp_s;
  scan.T_map_sensor = T_map_sensor;
  scan.points_sensor.clear();
  for (const auto& p : points_sensor) scan.points_sensor.push_back(p.cast<float>());
  queue_.push_back(std::move(scan));
  lock.unlock();
  wake_.notify_one();
  return true;
}

void ChangeMonitor::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && !busy_; });
}

ChangeMonitorStats ChangeMonitor::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::vector<MapChange> ChangeMonitor::changes() const {
  std::lock_guard<std::mutex> lock(evidence_mutex_);
  return evidence_.changes();
}

void ChangeMonitor::run() {
  double last_write_s = steadySeconds();
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, std::chrono::duration<double>(config_.write_period_s), [this] { return stop_ || !queue_.empty(); });
    if (!queue_.empty()) {
      Scan scan = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      observe(scan);
      lock.lock();
      busy_ = false;
      spare_.push_back(std::move(scan));
    }
    const bool done = stop_ && queue_.empty();
    if (done || steadySeconds() - last_write_s >= config_.write_period_s) {
      lock.unlock();
      applyPersistent(done);
      writeList();
      last_write_s = steadySeconds();
      lock.lock();
    }
    if (queue_.empty()) idle_.notify_all();
    if (done) return;
  }
}

// The evidence has its own mutex (changes() reads it from other threads): a vote takes milliseconds, and
// offer(), on the request path, must not wait for one.
void ChangeMonitor::observe(const Scan& scan) {
  loadTilesAround(scan.T_map_sensor.translation());
  const double start_s = steadySeconds();
  ObservationResult result;
  std::size_t tracked = 0;
  {
    std::lock_guard<std::mutex> lock(evidence_mutex_);
    result = evidence_.observe({scan.boat_id, scan.stamp_s, scan.T_map_sensor, &scan.points_sensor});
    tracked = evidence_.trackedVoxels();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.observe_ms += 1e3 * (steadySeconds() - start_s);
  stats_.tracked_voxels = tracked;
  if (result.used) {
    ++stats_.used;
  } else {
    ++stats_.ignored;
    stats_.last_ignored_reason = scan.boat_id + ": " + result.reason;
  }
}

// The tiles within the evidence's range of the sensor, each read once.
void ChangeMonitor::loadTilesAround(const Eigen::Vector3d& sensor_m) {
  const double reach_m = config_.evidence.max_range_m;
  const map::TileId low = map::tileOf(sensor_m.x() - reach_m, sensor_m.y() - reach_m, tile_size_m_);
  const map::TileId high = map::tileOf(sensor_m.x() + reach_m, sensor_m.y() + reach_m, tile_size_m_);
  for (std::int32_t iy = low.iy; iy <= high.iy; ++iy)
    for (std::int32_t ix = low.ix; ix <= high.ix; ++ix) {
      if (!tiles_read_.insert({ix, iy}).second) continue;
      MapTileFiles tile;
      try {
        tile = load_tile_({ix, iy});
        if (config_.judge_additions_by_free_space && !tile.bt_file.empty()) free_space_.addTile({ix, iy}, tile.bt_file);
      } catch (const std::exception& error) {  // a corrupt tile: no evidence there, the rest goes on
        std::fprintf(stderr, "map changes: %s\n", error.what());
        tile.points_map.clear();
      }
      {
        std::lock_guard<std::mutex> lock(evidence_mutex_);
        evidence_.addMapPoints(tile.points_map);
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (!tile.points_map.empty()) ++stats_.tiles_read;
    }
}

// The persistent changes as the map's next version, once their voxels have stopped turning persistent for
// apply_after_quiet_s (or at stop); the evidence of those written is spent (the map now holds them). A
// failed write is logged and tried again at the next period, the evidence kept.
void ChangeMonitor::applyPersistent(bool stopping) {
  if (!update_map_) return;
  std::vector<MapChange> persistent;
  std::size_t voxels = 0;
  {
    std::lock_guard<std::mutex> lock(evidence_mutex_);
    for (auto& change : evidence_.changes())
      if (change.persistent) voxels += change.voxels.size(), persistent.push_back(std::move(change));
  }
  const double now_s = steadySeconds();
  if (voxels != persistent_voxels_) persistent_voxels_ = voxels, persistent_since_s_ = now_s;
  if (persistent.empty() || (!stopping && now_s - persistent_since_s_ < config_.apply_after_quiet_s)) return;
  MapUpdateSummary summary;
  try {
    summary = update_map_(persistent);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map changes: %zu persistent changes not applied: %s\n", persistent.size(), error.what());
    return;
  }
  if (!summary.changed) return;
  {
    std::lock_guard<std::mutex> lock(evidence_mutex_);
    for (const std::size_t i : summary.applied_changes) evidence_.applied(persistent[i]);  // in the map now: spent
  }
  map_version_ = summary.map_version;
  if (config_.judge_additions_by_free_space) {  // the edited tiles' trees now hold what the fleet saw
    std::vector<map::TileId> edited = summary.tiles_changed;
    edited.insert(edited.end(), summary.tiles_added.begin(), summary.tiles_added.end());
    for (const map::TileId id : edited) {
      try {
        const MapTileFiles tile = load_tile_(id);
        if (!tile.bt_file.empty()) free_space_.addTile(id, tile.bt_file);
      } catch (const std::exception& error) {
        std::fprintf(stderr, "map changes: %s\n", error.what());
      }
    }
  }
  std::fprintf(stderr, "map changes: map version %lld written: %zu changes, %zu tiles changed, %zu added, %zu points added, %zu removed\n",
               summary.map_version, summary.records.size(), summary.tiles_changed.size(), summary.tiles_added.size(),
               summary.points_added, summary.points_removed);
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.changes_applied += summary.records.size();
  stats_.map_version = summary.map_version;
}

void ChangeMonitor::writeList() {
  std::vector<MapChange> changes;
  std::string evidence;
  {  // offer() waits for neither the listing nor the encoding: they hold the evidence's mutex only
    std::lock_guard<std::mutex> lock(evidence_mutex_);
    changes = evidence_.changes();
    if (!config_.changes_file.empty()) evidence = ChangeEvidenceFile::encode(evidence_, map_version_);
  }
  ChangeMonitorStats stats;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.pending = stats_.persistent = 0;
    for (const auto& c : changes) ++(c.persistent ? stats_.persistent : stats_.pending);
    stats = stats_;
  }
  if (on_list_) on_list_(changes, stats);
  if (config_.changes_file.empty()) return;
  const std::string text = changeListJson(changes, stats, map_version_, tile_size_m_);
  try {  // the evidence first: a list never names changes whose evidence is not on disk
    io::writeFileAtomically(evidenceFileOf(config_.changes_file), evidence);
    io::writeFileAtomically(config_.changes_file, text);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map changes: %s\n", error.what());
  }
}

}  // namespace rivermap::map_update
