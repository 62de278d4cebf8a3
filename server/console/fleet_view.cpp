#include "server/console/fleet_view.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "shared/dds/message_conversions.hpp"

namespace rivermap::console {

namespace {

template <typename T>
void dropOlderThan(std::deque<T>& samples, double oldest_host_s) {
  while (!samples.empty() && samples.front().host_s < oldest_host_s) samples.pop_front();
}

struct Ellipse {
  double major_m = 0.0, minor_m = 0.0, angle_rad = 0.0;
};

// The 1-sigma ellipse of the x-y block of a row-major 6x6 covariance; NaN or negative variances give zeros.
Ellipse horizontalEllipse(const double (&covariance)[36]) {
  Eigen::Matrix2d xy;
  xy << covariance[0], covariance[1], covariance[6], covariance[7];
  if (!xy.allFinite()) return {};
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(0.5 * (xy + xy.transpose()));
  const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major_axis = solver.eigenvectors().col(1);
  return {std::sqrt(values(1)), std::sqrt(values(0)), std::atan2(major_axis.y(), major_axis.x())};
}

double yawOf(const rivermap_msg_Pose& pose) {
  const Eigen::Matrix3d R = dds::toIsometry(pose).linear();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

const char* toString(DisplayMode mode) {
  switch (mode) {
    case DisplayMode::kFix: return "fix";
    case DisplayMode::kFloat: return "float";
    case DisplayMode::kOdometry: return "odometry";
    case DisplayMode::kGnssOnly: return "gnss-only";
    case DisplayMode::kInitializing: return "initializing";
    case DisplayMode::kLost: return "lost";
  }
  return "lost";
}

DisplayMode displayMode(rivermap_msg_PositioningMode mode, int gnss_quality) {
  switch (mode) {
    case rivermap_msg_MODE_OUTDOOR: return DisplayMode::kFix;
    case rivermap_msg_MODE_INDOOR: return gnss_quality == 5 ? DisplayMode::kFloat : DisplayMode::kOdometry;
    case rivermap_msg_MODE_GNSS_ONLY: return DisplayMode::kGnssOnly;
    case rivermap_msg_MODE_INITIALIZING: return DisplayMode::kInitializing;
    case rivermap_msg_MODE_LOST: return DisplayMode::kLost;
  }
  return DisplayMode::kLost;  // an enum value this console does not know
}

BoatRecord* FleetView::boat(const rivermap_msg_BoatId& id, double host_s) {
  const std::string name = dds::fromBounded(id);
  auto found = boats_.find(name);
  if (found == boats_.end()) {
    if (name.empty() || boats_.size() >= kMaxBoats) {
      ++samples_dropped_;
      return nullptr;
    }
    found = boats_.emplace(name, BoatRecord{}).first;
  }
  found->second.last_seen_host_s = host_s;
  return &found->second;
}

void FleetView::onBoatStatus(const rivermap_msg_BoatStatus& status, double host_s) {
  BoatRecord* record = boat(status.boat_id, host_s);
  if (!record) return;
  record->status = status;
  record->status_host_s = host_s;
  StatusPoint point;
  point.host_s = host_s;
  point.sigma_xy_m = horizontalEllipse(status.pose.covariance).major_m;
  point.correction_shift_m = status.last_correction_shift_m;
  point.correction_latency_ms = status.last_correction_latency_ms;
  point.corrections_refused = status.corrections_refused;
  record->history.push_back(point);
  dropOlderThan(record->history, host_s - history_s_);
}

void FleetView::onBoatPose(const rivermap_msg_BoatPose& pose, double host_s) {
  BoatRecord* record = boat(pose.boat_id, host_s);
  if (!record) return;
  const auto& position = pose.pose.pose.position_m;
  if (!std::isfinite(position[0]) || !std::isfinite(position[1])) {
    ++samples_dropped_;
    return;
  }
  PoseSample sample;
  sample.host_s = host_s;
  sample.stamp_s = dds::toSeconds(pose.stamp);
  sample.x_m = position[0];
  sample.y_m = position[1];
  sample.z_m = position[2];
  sample.yaw_rad = yawOf(pose.pose.pose);
  const Ellipse ellipse = horizontalEllipse(pose.pose.covariance);
  sample.sigma_major_m = ellipse.major_m;
  sample.sigma_minor_m = ellipse.minor_m;
  sample.ellipse_angle_rad = ellipse.angle_rad;
  sample.mode = displayMode(pose.mode, pose.gnss_quality);
  sample.latency_ms = pose.latency_ms;
  record->pose = sample;
  if (record->trail.empty() || host_s - record->trail.back().host_s >= kTrailStep_s) record->trail.push_back(sample);
  dropOlderThan(record->trail, host_s - trail_s_);
}

void FleetView::onFleetEntry(const rivermap_msg_FleetEntry& entry, double host_s) {
  BoatRecord* record = boat(entry.boat_id, host_s);
  if (!record) return;
  record->fleet = entry;
  record->fleet_host_s = host_s;
}

void FleetView::onServerStatus(const rivermap_msg_ServerStatus& status, double host_s) {
  ServerPoint point;
  point.host_s = host_s;
  point.latency_p50_ms = status.latency_p50_ms;
  point.latency_p99_ms = status.latency_p99_ms;
  point.queue_depth = status.queue_depth;
  if (server_.status && host_s > server_.status_host_s && status.requests_answered >= server_.status->requests_answered) {
    const double dt_s = host_s - server_.status_host_s;
    point.answered_per_s = static_cast<double>(status.requests_answered - server_.status->requests_answered) / dt_s;
    if (status.requests_rejected >= server_.status->requests_rejected)
      point.rejected_per_s = static_cast<double>(status.requests_rejected - server_.status->requests_rejected) / dt_s;
    if (status.requests_busy >= server_.status->requests_busy)
      point.busy_per_s = static_cast<double>(status.requests_busy - server_.status->requests_busy) / dt_s;
  }
  server_.status = status;
  server_.status_host_s = host_s;
  server_.history.push_back(point);
  dropOlderThan(server_.history, host_s - history_s_);
}

void FleetView::onCorrection(const rivermap_msg_Correction& correction, double host_s) {
  BoatRecord* record = boat(correction.boat_id, host_s);
  if (!record) return;
  CorrectionEntry entry;
  entry.host_s = host_s;
  entry.scan_stamp_s = dds::toSeconds(correction.scan_stamp);
  entry.request_id = correction.request_id;
  entry.status = correction.status;
  entry.reason = dds::fromBounded(correction.reason);
  entry.x_m = correction.pose.pose.position_m[0];
  entry.y_m = correction.pose.pose.position_m[1];
  entry.fitness_m = correction.fitness_m;
  entry.inlier_ratio = correction.inlier_ratio;
  entry.processing_ms = correction.processing_ms;
  entry.map_version = correction.map_version;
  record->corrections.push_back(std::move(entry));
  while (record->corrections.size() > kMaxCorrections) record->corrections.pop_front();
}

void FleetView::onCatalog(const rivermap_msg_TileCatalog& catalog, double host_s) {
  catalog_.map_id = dds::fromBounded(catalog.map_id);
  catalog_.map_version = catalog.map_version;
  catalog_.tile_size_m = catalog.tile_size_m;
  catalog_.tiles.assign(catalog.tiles._buffer, catalog.tiles._buffer + catalog.tiles._length);
  catalog_.host_s = host_s;
}

namespace {

const char* stateName(rivermap_msg_MapChangeState state) {
  switch (state) {
    case rivermap_msg_CHANGE_PENDING: return "pending";
    case rivermap_msg_CHANGE_PERSISTENT: return "persistent";
    case rivermap_msg_CHANGE_APPLIED: return "applied";
  }
  return "unknown";
}

template <typename Sequence>
std::vector<std::string> stringsOf(const Sequence& sequence) {
  std::vector<std::string> out;
  for (std::uint32_t i = 0; i < sequence._length; ++i) out.push_back(dds::fromBounded(sequence._buffer[i]));
  return out;
}

MapChangeRow rowOf(const rivermap_msg_MapChangeEntry& e) {
  MapChangeRow row;
  row.state = stateName(e.state);
  row.kind = e.kind == rivermap_msg_CHANGE_REMOVED ? "removed" : e.kind == rivermap_msg_CHANGE_ADDED ? "added" : "unknown";
  row.voxels = e.voxels;
  row.voxel_m = e.voxel_m;
  for (int a = 0; a < 3; ++a) {
    row.min_m[a] = e.min_m[a];
    row.max_m[a] = e.max_m[a];
  }
  row.boats = stringsOf(e.boats);
  row.days = stringsOf(e.days);
  row.boat_count = e.boat_count;
  row.day_count = e.day_count;
  row.first_seen_utc = dds::fromBounded(e.first_seen_utc);
  row.last_seen_utc = dds::fromBounded(e.last_seen_utc);
  row.votes_changed = e.votes_changed;
  row.votes_same = e.votes_same;
  row.applied_map_version = e.applied_map_version;
  row.applied_utc = dds::fromBounded(e.applied_utc);
  row.points_added = e.points_added;
  row.points_removed = e.points_removed;
  return row;
}

}  // namespace

void FleetView::onMapChanges(const rivermap_msg_MapChangeList& list, double host_s) {
  MapChangesRecord& record = map_changes_;
  record.server_id = dds::fromBounded(list.server_id);
  record.stamp_s = dds::toSeconds(list.stamp);
  record.map_version = list.map_version;
  record.scans_offered = list.scans_offered;
  record.scans_used = list.scans_used;
  record.scans_ignored = list.scans_ignored;
  record.scans_dropped = list.scans_dropped;
  record.last_ignored_reason = dds::fromBounded(list.last_ignored_reason);
  record.pending = list.pending;
  record.persistent = list.persistent;
  record.applied = list.applied;
  record.changes.clear();
  for (std::uint32_t i = 0; i < list.changes._length; ++i) record.changes.push_back(rowOf(list.changes._buffer[i]));
  record.host_s = host_s;
}

}  // namespace rivermap::console
