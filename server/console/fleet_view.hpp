#pragma once
// What the shore console knows of the fleet and the server: the last samples of the status topics, each boat's
// trail and history, its correction log, and the tile catalog. Fed by the DDS reader (console_reader), read by
// the HTTP API and the WebSocket (console_json). Times are the console's steady clock (host_s) where the
// console judges age, and the sample's own UTC stamp where it is shown.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rivermap/map_changes.h"
#include "rivermap/relocalization.h"
#include "rivermap/status.h"
#include "rivermap/tiles.h"

namespace rivermap::console {

/// How a boat is placed, as the console colours it: from BoatPose/BoatStatus mode and GNSS quality.
enum class DisplayMode { kFix, kFloat, kOdometry, kGnssOnly, kInitializing, kLost };
const char* toString(DisplayMode mode);
DisplayMode displayMode(rivermap_msg_PositioningMode mode, int gnss_quality);

/// One pose of a boat (BoatPose: T_map_body) with its horizontal 1-sigma ellipse.
struct PoseSample {
  double host_s = 0.0;
  double stamp_s = 0.0;
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
  double sigma_major_m = 0.0, sigma_minor_m = 0.0, ellipse_angle_rad = 0.0;  ///< of the x-y covariance block
  DisplayMode mode = DisplayMode::kInitializing;
  double latency_ms = 0.0;
};

/// One BoatStatus, reduced to what the charts draw.
struct StatusPoint {
  double host_s = 0.0;
  double sigma_xy_m = 0.0;          ///< sqrt of the largest eigenvalue of the x-y covariance
  double correction_shift_m = -1.0; ///< negative: none yet
  double correction_latency_ms = -1.0;
  std::uint32_t corrections_refused = 0;
};

/// One answer the server sent this boat (rivermap/correction).
struct CorrectionEntry {
  double host_s = 0.0;
  double scan_stamp_s = 0.0;
  std::uint32_t request_id = 0;
  rivermap_msg_CorrectionStatus status = rivermap_msg_CORRECTION_OK;
  std::string reason;
  double x_m = 0.0, y_m = 0.0;
  double fitness_m = 0.0, inlier_ratio = 0.0, processing_ms = 0.0;
  std::uint32_t map_version = 0;
};

struct BoatRecord {
  std::optional<rivermap_msg_BoatStatus> status;
  double status_host_s = -1.0;
  std::optional<PoseSample> pose;         ///< the newest BoatPose
  std::deque<PoseSample> trail;           ///< thinned to one per FleetView::kTrailStep_s, over trail_s
  std::deque<StatusPoint> history;        ///< one per BoatStatus, over history_s
  std::deque<CorrectionEntry> corrections;///< the newest kMaxCorrections answers
  std::optional<rivermap_msg_FleetEntry> fleet;  ///< the server's view of this boat
  double fleet_host_s = -1.0;
  double last_seen_host_s = -1.0;         ///< any sample of this boat
};

struct ServerPoint {
  double host_s = 0.0;
  double answered_per_s = 0.0, rejected_per_s = 0.0, busy_per_s = 0.0;
  double latency_p50_ms = 0.0, latency_p99_ms = 0.0;
  std::uint32_t queue_depth = 0;
};

struct ServerRecord {
  std::optional<rivermap_msg_ServerStatus> status;
  double status_host_s = -1.0;
  std::deque<ServerPoint> history;  ///< one per ServerStatus, over history_s
};

struct CatalogRecord {
  std::string map_id;
  std::uint32_t map_version = 0;
  double tile_size_m = 0.0;
  std::vector<rivermap_msg_CatalogTile> tiles;
  double host_s = -1.0;
};

/// One change of the server's list (MapChangeEntry), in plain strings.
struct MapChangeRow {
  std::string state, kind;  ///< "pending" / "persistent" / "applied"; "added" / "removed"
  std::uint32_t voxels = 0;
  double voxel_m = 0.0;
  double min_m[3] = {0, 0, 0}, max_m[3] = {0, 0, 0};
  std::vector<std::string> boats, days;  ///< the first kMaxChangeBoats
  std::uint32_t boat_count = 0, day_count = 0;
  std::string first_seen_utc, last_seen_utc;
  std::uint64_t votes_changed = 0, votes_same = 0;
  std::uint32_t applied_map_version = 0, points_added = 0, points_removed = 0;
  std::string applied_utc;
};

/// The server's last MapChangeList.
struct MapChangesRecord {
  std::string server_id;
  double stamp_s = 0.0;
  std::uint32_t map_version = 0;
  std::uint64_t scans_offered = 0, scans_used = 0, scans_ignored = 0, scans_dropped = 0;
  std::string last_ignored_reason;
  std::uint32_t pending = 0, persistent = 0, applied = 0;
  std::vector<MapChangeRow> changes;
  double host_s = -1.0;  ///< negative: none received (the server watches no changes, or none yet)
};

class FleetView {
 public:
  static constexpr double kTrailStep_s = 1.0;
  static constexpr std::size_t kMaxCorrections = 200;
  static constexpr std::size_t kMaxBoats = 1024;  ///< a flood of invented boat ids cannot grow the console without end

  explicit FleetView(double trail_s = 300.0, double history_s = 600.0) : trail_s_(trail_s), history_s_(history_s) {}

  void onBoatStatus(const rivermap_msg_BoatStatus& status, double host_s);
  void onBoatPose(const rivermap_msg_BoatPose& pose, double host_s);
  void onFleetEntry(const rivermap_msg_FleetEntry& entry, double host_s);
  void onServerStatus(const rivermap_msg_ServerStatus& status, double host_s);
  void onCorrection(const rivermap_msg_Correction& correction, double host_s);
  void onCatalog(const rivermap_msg_TileCatalog& catalog, double host_s);
  void onMapChanges(const rivermap_msg_MapChangeList& list, double host_s);

  const std::map<std::string, BoatRecord>& boats() const { return boats_; }
  const ServerRecord& server() const { return server_; }
  const CatalogRecord& catalog() const { return catalog_; }
  const MapChangesRecord& mapChanges() const { return map_changes_; }
  /// Counts samples dropped because they named no boat or one past kMaxBoats.
  std::size_t samplesDropped() const { return samples_dropped_; }

 private:
  BoatRecord* boat(const rivermap_msg_BoatId& id, double host_s);

  double trail_s_, history_s_;
  std::map<std::string, BoatRecord> boats_;
  ServerRecord server_;
  CatalogRecord catalog_;
  MapChangesRecord map_changes_;
  std::size_t samples_dropped_ = 0;
};

}  // namespace rivermap::console
