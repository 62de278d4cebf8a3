#include "server/service/shore_server.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "rivermap/relocalization.h"
#include "rivermap/tiles.h"
#include "server/service/map_change_message.hpp"
#include "server/service/tile_transfer.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dds/message_conversions.hpp"
#include "shared/dds/scan_codec.hpp"
#include "shared/geo/projection_json.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/map/map_folder.hpp"
#include "shared/map/sha256.hpp"

#include <nlohmann/json.hpp>

namespace rivermap::service {

namespace {


double utcSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int toCorrectionStatus(relocalization::RelocalizationStatus status) {
  switch (status) {
    case relocalization::RelocalizationStatus::kOk: return rivermap_msg_CORRECTION_OK;
    case relocalization::RelocalizationStatus::kDegenerate: return rivermap_msg_CORRECTION_DEGENERATE;
    case relocalization::RelocalizationStatus::kNoMap: return rivermap_msg_CORRECTION_NO_MAP;
    case relocalization::RelocalizationStatus::kFailed: return rivermap_msg_CORRECTION_FAILED;
  }
  return rivermap_msg_CORRECTION_FAILED;
}

constexpr int kMaxTakes = 16;

}  // namespace

ShoreServer::ShoreServer(ShoreServerConfig config)
    : config_(std::move(config)),
      store_(config_.map_folder, config_.tiles),
      source_(store_),
      prefetcher_(store_, config_.prefetch),
      participant_(config_.domain_id, config_.dds_profile_xml, config_.security_folder),
      upload_reader_(participant_.createReader(dds::Topic::kScanUpload, dds::kEveryBoatPartition)),
      tile_request_reader_(participant_.createReader(dds::Topic::kTileRequest, dds::kEveryBoatPartition)),
      boat_writers_(participant_),
      upload_senders_(upload_reader_),
      tile_request_senders_(tile_request_reader_),
      throttle_(config_.throttle) {
  catalog_writer_ = participant_.createWriter(dds::Topic::kTileCatalog, dds::kFleetPartition);
  server_status_writer_ = participant_.createWriter(dds::Topic::kServerStatus, dds::kFleetPartition);
  fleet_writer_ = participant_.createWriter(dds::Topic::kFleetStatus, dds::kFleetPartition);

  waitset_ = dds_create_waitset(participant_.handle());
  dds_waitset_attach(waitset_, dds_create_readcondition(upload_reader_, DDS_ANY_STATE), 0);
  dds_waitset_attach(waitset_, dds_create_readcondition(tile_request_reader_, DDS_ANY_STATE), 1);

  if (config_.watch_map_changes) {
    map_changes_writer_ = participant_.createWriter(dds::Topic::kMapChanges, dds::kFleetPartition);
    // The map holds its height band only: what lies above or below it is not the map's to change.
    auto& evidence = config_.map_changes.evidence;
    const auto manifest = store_.manifest();
    evidence.min_z_m = std::max(evidence.min_z_m, manifest->band.map_z_min_m);
    evidence.max_z_m = std::min(evidence.max_z_m, manifest->band.map_z_max_m);
    map_update::MapUpdater updater;
    if (config_.apply_map_changes) updater = [this](const std::vector<map_update::MapChange>& persistent) { return updateMap(persistent); };
    map_changes_ = std::make_unique<map_update::ChangeMonitor>(
        config_.map_changes, manifest->tile_size_m, manifest->map_version,
        [this](map::TileId id) {
          const auto current = store_.manifest();
          const map::TileEntry* entry = current->findTile(id);
          if (!entry) return map_update::MapTileFiles{};
          return map_update::MapTileFiles{map::readTilePoints(store_.folder(), *entry), store_.folder() / entry->bt};
        },
        std::move(updater), [this](const std::vector<map_update::MapChange>& changes, const map_update::ChangeMonitorStats& stats) {
          publishMapChanges(changes, stats);
        });
  }
  const std::size_t workers = std::max<std::size_t>(1, config_.workers);
  for (std::size_t i = 0; i < workers; ++i)
    relocalizers_.push_back(std::make_unique<relocalization::Relocalizer>(source_, config_.relocalizer));
  queue_ = std::make_unique<WorkQueue<Job>>(workers, config_.queue_capacity,
                                            [this](Job& job, std::size_t worker) { relocalize(job, worker); });
  started_s_ = steadySeconds();
  if (!config_.standby_for.empty()) {  // standing by from the start: the active server has the timeout to show up
    active_status_reader_ = participant_.createReader(dds::Topic::kServerStatus, dds::kFleetPartition);
    active_seen_s_ = started_s_;
    answering_ = false;
  }
  publishCatalog();
}

ShoreServer::~ShoreServer() { queue_->stop(); }

ShoreServerCounters ShoreServer::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

map_update::MapUpdateSummary ShoreServer::updateMap(const std::vector<map_update::MapChange>& persistent) {
  map_update::MapUpdateSummary summary =
      map_update::writeMapUpdate(config_.map_folder, persistent, config_.map_changes.evidence.voxel_m, config_.tiles.tile);
  if (!summary.changed) return summary;
  try {  // the folder holds the new version now: whatever the reload does, the changes are written (spent)
    const std::size_t dropped = store_.reload();
    std::fprintf(stderr, "rivermap-server: serving map version %lld (%zu loaded tiles to read again)\n", summary.map_version, dropped);
    catalog_changed_ = true;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-server: map version %lld written but not served (restart the server): %s\n",
                 summary.map_version, error.what());
  }
  return summary;
}

// On the change monitor's thread, each time it writes its list: for the console.
void ShoreServer::publishMapChanges(const std::vector<map_update::MapChange>& changes, const map_update::ChangeMonitorStats& stats) {
  const MapChangeMessage message(config_.server_id, utcSeconds(), changes, stats, *store_.manifest(), config_.map_changes.evidence.voxel_m);
  const dds_return_t rc = dds_write(map_changes_writer_, &message.sample());
  if (rc != DDS_RETCODE_OK) std::fprintf(stderr, "rivermap-server: map changes not published: %s\n", dds::ddsError(rc).c_str());
}

void ShoreServer::publishCatalog() {
  const auto snapshot = store_.manifest();
  const auto& manifest = *snapshot;
  std::vector<rivermap_msg_CatalogTile> tiles(manifest.tiles.size());
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const auto& entry = manifest.tiles[i];
    auto& tile = tiles[i];
    tile.tile.ix = entry.id.ix;
    tile.tile.iy = entry.id.iy;
    tile.tile.version = static_cast<std::uint32_t>(entry.version);
    tile.point_count = static_cast<std::uint32_t>(entry.points);
    std::error_code gone;  // a file a later map update replaced meanwhile: 0 bytes, not the DDS thread's end
    tile.pcd_bytes = static_cast<std::uint32_t>(std::filesystem::file_size(config_.map_folder / entry.pcd, gone));
    tile.bt_bytes = static_cast<std::uint32_t>(std::filesystem::file_size(config_.map_folder / entry.bt, gone));
    dds::copyBounded(tile.pcd_sha256, entry.pcd_sha256);
    dds::copyBounded(tile.bt_sha256, entry.bt_sha256);
  }
  rivermap_msg_TileCatalog catalog{};
  dds::copyBounded(catalog.map_id, config_.map_id);
  catalog.map_version = static_cast<std::uint32_t>(manifest.map_version);
  const std::string projection = geo::toJson(manifest.projection).dump();
  dds::copyBounded(catalog.projection, projection);
  catalog.tile_size_m = manifest.tile_size_m;
  catalog.tiles._buffer = tiles.data();
  catalog.tiles._length = catalog.tiles._maximum = static_cast<std::uint32_t>(tiles.size());
  const dds_return_t rc = dds_write(catalog_writer_, &catalog);
  if (rc != DDS_RETCODE_OK) std::fprintf(stderr, "rivermap-server: catalog not published: %s\n", dds::ddsError(rc).c_str());
}

bool ShoreServer::fromItsOwnPartition(SenderPartitions& senders, const dds_sample_info_t& info, const std::string& claimed,
                                      const char* what) {
  const std::string& partition = senders.partitionOf(info);
  if (!claimed.empty() && dds::boatOfPartition(partition) == claimed) return true;
  std::uint64_t dropped = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped = ++counters_.wrong_partition;
  }
  if (dropped <= 10 || dropped % 1000 == 0)  // a flood of them must not flood the log
    std::fprintf(stderr, "rivermap-server: %s for boat '%s' dropped: it came from partition '%s' (%llu dropped)\n",
                 what, claimed.c_str(), partition.c_str(), static_cast<unsigned long long>(dropped));
  return false;
}

bool ShoreServer::inOurRegion(const Eigen::Vector2d& position_m) {
  if (config_.region.contains(position_m)) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.other_region;
  return false;
}

void ShoreServer::tellThrottled(const rivermap_msg_ScanUpload& upload, const std::string& boat, double now_s) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.throttled = throttle_.refused();
  }
  const std::uint64_t refused = throttle_.refusedSinceLastNotice(boat, now_s, 1.0);
  if (refused == 0) return;  // told less than a second ago
  char reason[128];
  std::snprintf(reason, sizeof(reason), "throttled: over %.2f uploads/s (%llu refused since the last notice)",
                throttle_.config().max_rate_hz, static_cast<unsigned long long>(refused));
  reject(upload.boat_id, upload.request_id, upload.scan_stamp, rivermap_msg_CORRECTION_REJECTED, reason);
}

void ShoreServer::reject(const char* boat_id, std::uint32_t request_id, const rivermap_msg_Stamp& stamp, int status,
                         const std::string& reason) {
  rivermap_msg_Correction correction{};
  dds::copyBounded(correction.boat_id, std::string(boat_id, strnlen(boat_id, sizeof(correction.boat_id) - 1)));
  correction.request_id = request_id;
  correction.status = static_cast<rivermap_msg_CorrectionStatus>(status);
  dds::copyBounded(correction.reason, reason);
  correction.scan_stamp = stamp;
  correction.pose.pose.orientation_xyzw[3] = 1.0;
  correction.map_version = static_cast<std::uint32_t>(store_.manifest()->map_version);
  dds_write(boat_writers_.writerFor(dds::Topic::kCorrection, correction.boat_id), &correction);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.rejected;
  if (status == rivermap_msg_CORRECTION_BUSY) ++counters_.busy;
  const auto record = boats_.find(correction.boat_id);
  if (record != boats_.end()) {
    ++record->second.entry.rejected;
    record->second.entry.last_status = static_cast<std::uint32_t>(status);
  }
}

void ShoreServer::takeUploads(double now_s) {
  void* samples[kMaxTakes] = {nullptr};
  dds_sample_info_t infos[kMaxTakes];
  for (;;) {
    const int n = dds_take(upload_reader_, samples, infos, kMaxTakes, kMaxTakes);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& upload = *static_cast<const rivermap_msg_ScanUpload*>(samples[i]);
      if (!fromItsOwnPartition(upload_senders_, infos[i], dds::fromBounded(upload.boat_id), "upload")) continue;
      if (!answering_) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.standing_by;
        continue;
      }
      const std::string problem = dds::validateUpload(upload);
      if (!problem.empty()) {
        reject(upload.boat_id, upload.request_id, upload.scan_stamp, rivermap_msg_CORRECTION_REJECTED,
               "malformed upload: " + problem);
        continue;
      }
      if (!inOurRegion(Eigen::Vector2d(upload.prior.pose.position_m[0], upload.prior.pose.position_m[1]))) continue;
      const std::string boat(upload.boat_id);
      if (!config_.boats.empty() && config_.boats.count(boat) == 0) {
        reject(upload.boat_id, upload.request_id, upload.scan_stamp, rivermap_msg_CORRECTION_REJECTED,
               "unknown boat '" + boat + "' (not in the server's fleet list)");
        continue;
      }
      if (!throttle_.admit(boat, now_s)) {
        tellThrottled(upload, boat, now_s);
        continue;
      }
      Job job;
      job.boat_id = boat;
      job.request_id = upload.request_id;
      job.scan_stamp = upload.scan_stamp;
      job.arrival_s = now_s;
      dds::decodeScan(upload, job.request.scan_sensor);
      job.request.T_map_sensor_prior = dds::toIsometry(upload.prior.pose);
      job.request.prior_covariance = dds::toCovariance(upload.prior);
      job.request.stamp_s = dds::toSeconds(upload.scan_stamp);
      prefetcher_.observe(boat, job.request.stamp_s, job.request.T_map_sensor_prior.translation().head<2>());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& record = boats_[boat];
        dds::copyBounded(record.entry.boat_id, boat);
        record.entry.last_request = upload.scan_stamp;
        ++record.entry.requests;
      }
      if (!queue_->push(std::move(job)))
        reject(upload.boat_id, upload.request_id, upload.scan_stamp, rivermap_msg_CORRECTION_BUSY,
               "server busy: " + std::to_string(config_.queue_capacity) + " requests queued");
    }
    dds_return_loan(upload_reader_, samples, n);
  }
}

void ShoreServer::relocalize(Job& job, std::size_t worker) {
  relocalization::RelocalizationResult result;
  try {
    result = relocalizers_[worker]->relocalize(job.request);
  } catch (const std::exception& error) {  // a corrupt tile: answer, and keep serving the rest of the map
    result.status = relocalization::RelocalizationStatus::kFailed;
    result.reason = std::string("map error: ") + error.what();
  }
  rivermap_msg_Correction correction{};
  dds::copyBounded(correction.boat_id, job.boat_id);
  correction.request_id = job.request_id;
  correction.status = static_cast<rivermap_msg_CorrectionStatus>(toCorrectionStatus(result.status));
  dds::copyBounded(correction.reason, result.reason);
  correction.scan_stamp = job.scan_stamp;
  dds::toMessage(result.T_map_sensor, result.covariance, correction.pose);
  correction.fitness_m = result.fitness_m;
  correction.inlier_ratio = result.inlier_ratio;
  for (int a = 0; a < 6; ++a) correction.degenerate_axes[a] = result.degenerate[a];
  correction.map_version = static_cast<std::uint32_t>(store_.manifest()->map_version);
  const double done_s = steadySeconds();
  correction.processing_ms = 1e3 * (done_s - job.arrival_s);
  dds_write(boat_writers_.writerFor(dds::Topic::kCorrection, job.boat_id), &correction);
  latency_.add(done_s, correction.processing_ms);
  // Only a verified answer places a scan well enough to vote on the map (a degenerate one may slide along a bank).
  if (map_changes_ && result.status == relocalization::RelocalizationStatus::kOk)
    map_changes_->offer(job.boat_id, job.request.stamp_s, result.T_map_sensor, job.request.scan_sensor);

  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.answered;
  if (result.status == relocalization::RelocalizationStatus::kOk) ++counters_.ok;
  auto& entry = boats_[job.boat_id].entry;
  if (result.status == relocalization::RelocalizationStatus::kOk) {
    ++entry.corrections_ok;
  } else {
    ++entry.corrections_not_ok;
  }
  entry.last_status = static_cast<std::uint32_t>(correction.status);
  entry.last_processing_ms = correction.processing_ms;
  entry.last_position_m[0] = result.T_map_sensor.translation().x();
  entry.last_position_m[1] = result.T_map_sensor.translation().y();
}

void ShoreServer::takeTileRequests() {
  void* samples[kMaxTakes] = {nullptr};
  dds_sample_info_t infos[kMaxTakes];
  for (;;) {
    const int n = dds_take(tile_request_reader_, samples, infos, kMaxTakes, kMaxTakes);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto& request = *static_cast<const rivermap_msg_TileRequest*>(samples[i]);
      if (!fromItsOwnPartition(tile_request_senders_, infos[i], dds::fromBounded(request.boat_id), "tile request")) continue;
      if (!inOurRegion(Eigen::Vector2d(request.center_m[0], request.center_m[1]))) continue;
      if (!answering_) {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.standing_by;
        continue;
      }
      answerTileRequest(request);
    }
    dds_return_loan(tile_request_reader_, samples, n);
  }
}

void ShoreServer::answerTileRequest(const rivermap_msg_TileRequest& request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.tile_requests;
  }
  std::map<map::TileId, long long> held;
  for (std::uint32_t h = 0; h < request.held._length; ++h) {
    const auto& v = request.held._buffer[h];
    held[{v.ix, v.iy}] = v.version;
  }
  const double radius = std::isfinite(request.radius_m) ? std::clamp(request.radius_m, 0.0, 5000.0) : 0.0;
  const Eigen::Vector2d centre(request.center_m[0], request.center_m[1]);
  const auto files = centre.allFinite() ? planTileTransfer(*store_.manifest(), centre, radius, held) : std::vector<TileFileToSend>{};
  rivermap_msg_TileChunk message{};
  const std::string boat = dds::fromBounded(request.boat_id);
  dds::copyBounded(message.boat_id, boat);
  message.request_id = request.request_id;
  const dds_entity_t writer = boat_writers_.writerFor(dds::Topic::kTileChunk, boat);
  if (files.empty()) {  // "you are up to date"
    dds_write(writer, &message);
    return;
  }
  for (const auto& file : files) sendTileFile(file, writer, message);
}

void ShoreServer::sendTileFile(const TileFileToSend& file, dds_entity_t writer, rivermap_msg_TileChunk& message) {
  std::string bytes;
  try {
    bytes = io::readFile(config_.map_folder / file.relative_path);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rivermap-server: tile not sent: %s\n", error.what());
    return;
  }
  if (map::sha256Hex(bytes) != file.sha256) {
    std::fprintf(stderr, "rivermap-server: tile not sent: %s: checksum mismatch with map.json\n", file.relative_path.c_str());
    return;
  }
  message.tile.ix = file.tile.ix;
  message.tile.iy = file.tile.iy;
  message.tile.version = static_cast<std::uint32_t>(file.version);
  message.file = file.kind == TileFileKind::kPcd ? rivermap_msg_TILE_PCD : rivermap_msg_TILE_OCTOMAP;
  message.total_bytes = static_cast<std::uint32_t>(bytes.size());
  dds::copyBounded(message.sha256, file.sha256);
  const std::size_t count = chunkCount(bytes.size(), rivermap_msg_kMaxChunkBytes);
  message.chunk_count = static_cast<std::uint32_t>(count);
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t begin = c * rivermap_msg_kMaxChunkBytes;
    const std::size_t length = std::min<std::size_t>(rivermap_msg_kMaxChunkBytes, bytes.size() - begin);
    message.chunk_index = static_cast<std::uint32_t>(c);
    message.data._buffer = reinterpret_cast<std::uint8_t*>(bytes.data() + begin);
    message.data._length = message.data._maximum = static_cast<std::uint32_t>(length);
    dds_write(writer, &message);
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.chunks_sent;
  }
  message.data._buffer = nullptr;  // `bytes` goes now
  message.data._length = message.data._maximum = 0;
}

void ShoreServer::publishStatus(double now_s) {
  const auto stats = store_.stats();
  rivermap_msg_ServerStatus status{};
  dds::copyBounded(status.server_id, config_.server_id);
  status.stamp = dds::toStamp(utcSeconds());
  status.uptime_s = now_s - started_s_;
  status.map_version = static_cast<std::uint32_t>(store_.manifest()->map_version);
  status.tiles_total = static_cast<std::uint32_t>(stats.tiles_in_map);
  status.tiles_loaded = static_cast<std::uint32_t>(stats.tiles_loaded);
  status.tile_memory_bytes = stats.memory_bytes;
  status.workers = static_cast<std::uint32_t>(queue_->workers());
  status.queue_depth = static_cast<std::uint32_t>(queue_->depth());
  status.latency_p50_ms = latency_.quantile(0.5);
  status.latency_p99_ms = latency_.quantile(0.99);
  std::vector<rivermap_msg_FleetEntry> fleet;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status.requests_answered = counters_.answered;
    status.requests_rejected = counters_.rejected;
    status.requests_busy = counters_.busy;
    status.boats_seen = static_cast<std::uint32_t>(boats_.size());
    status.samples_wrong_partition = counters_.wrong_partition;
    status.uploads_throttled = counters_.throttled;
    for (const auto& [name, record] : boats_) fleet.push_back(record.entry);
  }
  dds_write(server_status_writer_, &status);
  for (const auto& entry : fleet) dds_write(fleet_writer_, &entry);
}

bool ShoreServer::watchActive(double now_s) {
  if (config_.standby_for.empty()) return true;
  void* samples[kMaxTakes] = {nullptr};
  dds_sample_info_t infos[kMaxTakes];
  for (int n = 0; (n = dds_take(active_status_reader_, samples, infos, kMaxTakes, kMaxTakes)) > 0;) {
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data && dds::fromBounded(static_cast<const rivermap_msg_ServerStatus*>(samples[i])->server_id) == config_.standby_for)
        active_seen_s_ = now_s;
    dds_return_loan(active_status_reader_, samples, n);
  }
  const bool answer = now_s - active_seen_s_ >= config_.standby_timeout_s;
  if (answer && !answering_) {
    std::fprintf(stderr, "rivermap-server: taking over from '%s': no status from it for %.1f s\n", config_.standby_for.c_str(),
                 now_s - active_seen_s_);
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.takeovers;
  } else if (!answer && answering_) {
    std::fprintf(stderr, "rivermap-server: '%s' is back: standing by\n", config_.standby_for.c_str());
  }
  return answer;
}

void ShoreServer::run(const std::atomic<bool>& stop, const std::function<void(double)>& on_tick) {
  double next_status_s = 0.0;
  while (!stop.load()) {
    dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(100));
    const double now_s = steadySeconds();
    answering_ = watchActive(now_s);
    takeUploads(now_s);
    takeTileRequests();
    if (catalog_changed_.exchange(false)) publishCatalog();
    if (now_s >= next_status_s) {
      publishStatus(now_s);
      next_status_s = now_s + config_.status_period_s;
    }
    if (on_tick) on_tick(now_s);
  }
  queue_->stop();
}

}  // namespace rivermap::service
