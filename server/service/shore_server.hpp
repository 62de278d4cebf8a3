#pragma once
// The shore server (docs/service.md): holds one map folder, answers relocalization requests of the whole
// fleet with a worker pool, serves tiles differentially, and publishes the tile catalog, the fleet's status
// and its own health over DDS. run() returns when `stop` becomes true (SIGTERM in rivermap-server).
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "server/map_store/tile_store.hpp"
#include "server/map_update/change_monitor.hpp"
#include "server/relocalization/relocalizer.hpp"
#include "server/service/boat_writers.hpp"
#include "server/service/latency_window.hpp"
#include "server/service/sender_partition.hpp"
#include "server/service/service_region.hpp"
#include "server/service/store_tile_source.hpp"
#include "server/service/tile_prefetcher.hpp"
#include "server/service/tile_transfer.hpp"
#include "server/service/upload_throttle.hpp"
#include "server/service/work_queue.hpp"
#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"
#include "shared/dds/participant.hpp"

namespace rivermap::service {

struct ShoreServerConfig {
  std::filesystem::path map_folder;
  std::string map_id = "rivermap";
  dds_domainid_t domain_id = 0;
  std::string dds_profile_xml;   ///< a Cyclone configuration (deploy/dds/*.xml, expanded); empty: defaults
  std::filesystem::path security_folder;  ///< DDS Security identity (rivermap-pki enrol server); empty: plain
  std::string server_id = "rivermap-server";
  std::size_t workers = 2;       ///< relocalization threads (one per core)
  std::size_t queue_capacity = 32;
  std::set<std::string> boats;   ///< boats served; empty: any boat
  ServiceRegion region;          ///< uploads and tile requests answered: those whose prior / centre lies in it
  /// A standby: the server_id of the server it stands in for. It answers nothing while that server's status
  /// arrives, and everything of its region from standby_timeout_s after the last one (docs/service.md).
  std::string standby_for;
  double standby_timeout_s = 3.0;
  UploadThrottleConfig throttle; ///< per-boat upload rate
  double status_period_s = 1.0;
  map_store::TileStoreConfig tiles;
  TilePrefetchConfig prefetch;   ///< tiles ahead of each boat, loaded before its requests need them
  relocalization::RelocalizerConfig relocalizer;
  /// Map updates (docs/service.md): the verified scans vote on what changed since the map was built.
  bool watch_map_changes = false;
  map_update::ChangeMonitorConfig map_changes;
  /// With watch_map_changes: persistent changes are written into the map folder as its next version, served
  /// from then on and announced in the catalog (boats fetch the changed tiles).
  bool apply_map_changes = false;
};

struct ShoreServerCounters {
  std::uint64_t answered = 0, ok = 0, rejected = 0, busy = 0, tile_requests = 0, chunks_sent = 0;
  std::uint64_t wrong_partition = 0;  ///< samples dropped: their boat_id is not their partition's boat
  std::uint64_t throttled = 0;        ///< uploads dropped: over their boat's rate
  std::uint64_t other_region = 0;     ///< uploads and tile requests left to another region's server
  std::uint64_t standing_by = 0;      ///< uploads and tile requests left to the active server (a standby)
  std::uint64_t takeovers = 0;        ///< times a standby began answering
};

class ShoreServer {
 public:
  /// Opens the map (InputError naming the file or field) and the DDS entities (std::runtime_error).
  explicit ShoreServer(ShoreServerConfig config);
  ~ShoreServer();

  /// Serves until `stop`; `on_tick(now_s)` runs on this thread after every wait (at least every 0.1 s).
  void run(const std::atomic<bool>& stop, const std::function<void(double)>& on_tick = {});
  ShoreServerCounters counters() const;
  std::shared_ptr<const map::MapManifest> manifest() const { return store_.manifest(); }
  map_store::TileStoreStats tileStats() const { return store_.stats(); }
  TilePrefetchStats prefetchStats() const { return prefetcher_.stats(); }
  /// nullptr unless watch_map_changes.
  const map_update::ChangeMonitor* mapChanges() const { return map_changes_.get(); }

 private:
  struct Job {
    std::string boat_id;
    std::uint32_t request_id = 0;
    rivermap_msg_Stamp scan_stamp{};
    double arrival_s = 0.0;  ///< steady clock
    relocalization::RelocalizationRequest request;
  };
  struct BoatRecord {
    rivermap_msg_FleetEntry entry{};
  };
  void publishCatalog();
  void publishMapChanges(const std::vector<map_update::MapChange>& changes, const map_update::ChangeMonitorStats& stats);
  /// The monitor's thread: the map's next version written and taken by the store.
  map_update::MapUpdateSummary updateMap(const std::vector<map_update::MapChange>& persistent);
  void publishStatus(double now_s);
  void takeUploads(double now_s);
  void takeTileRequests();
  /// A standby's watch of the active server: false while it is alive (its status is recent).
  bool watchActive(double now_s);
  void answerTileRequest(const rivermap_msg_TileRequest& request);
  void sendTileFile(const TileFileToSend& file, dds_entity_t writer, rivermap_msg_TileChunk& message);
  void relocalize(Job& job, std::size_t worker);
  /// False (the sample is dropped and counted) when `claimed` is not the boat of the writer's partition.
  /// False (counted) when `position_m` is another region's.
  bool inOurRegion(const Eigen::Vector2d& position_m);
  bool fromItsOwnPartition(SenderPartitions& senders, const dds_sample_info_t& info, const std::string& claimed,
                           const char* what);
  void tellThrottled(const rivermap_msg_ScanUpload& upload, const std::string& boat, double now_s);
  void reject(const char* boat_id, std::uint32_t request_id, const rivermap_msg_Stamp& stamp, int status,
              const std::string& reason);

  ShoreServerConfig config_;
  map_store::TileStore store_;
  StoreTileSource source_;
  TilePrefetcher prefetcher_;
  dds::Participant participant_;
  dds_entity_t upload_reader_ = 0, tile_request_reader_ = 0, active_status_reader_ = 0;
  double active_seen_s_ = 0.0;  ///< steady time of the active server's last status (a standby)
  bool answering_ = true;       ///< false while a standby's active server is alive
  dds_entity_t catalog_writer_ = 0, server_status_writer_ = 0, fleet_writer_ = 0, map_changes_writer_ = 0;
  BoatWriters boat_writers_;  ///< corrections and tile chunks, one partition per boat
  SenderPartitions upload_senders_, tile_request_senders_;
  UploadThrottle throttle_;  ///< used by the DDS thread only
  dds_entity_t waitset_ = 0;
  std::vector<std::unique_ptr<relocalization::RelocalizationMethod>> relocalizers_;  ///< one per worker (not thread-safe)
  LatencyWindow latency_;
  double started_s_ = 0.0;
  std::atomic<bool> catalog_changed_{false};  ///< a map update since the last catalog

  mutable std::mutex mutex_;  // counters_ and boats_
  ShoreServerCounters counters_;
  std::map<std::string, BoatRecord> boats_;
  std::unique_ptr<map_update::ChangeMonitor> map_changes_;  // after the store it reads, before the workers that feed it
  std::unique_ptr<WorkQueue<Job>> queue_;  // last: its workers stop first
};

}  // namespace rivermap::service
