#include "server/console/console_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "shared/dds/message_conversions.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::console {

using nlohmann::json;

namespace {


// A number for JSON: NaN and infinities become null rather than invalid JSON.
json number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

// The status topics say "none yet" with a negative value; JSON says it with null.
json numberOrNone(double value) { return value >= 0.0 ? number(value) : json(nullptr); }

json poseJson(const PoseSample& pose, const ClockMap& clock) {
  return {{"x_m", number(pose.x_m)},
          {"y_m", number(pose.y_m)},
          {"z_m", number(pose.z_m)},
          {"yaw_rad", number(pose.yaw_rad)},
          {"sigma_major_m", number(pose.sigma_major_m)},
          {"sigma_minor_m", number(pose.sigma_minor_m)},
          {"ellipse_angle_rad", number(pose.ellipse_angle_rad)},
          {"mode", toString(pose.mode)},
          {"stamp_utc_s", pose.stamp_s},
          {"age_s", clock.age(pose.host_s)},
          {"latency_ms", number(pose.latency_ms)}};
}

json trailJson(const BoatRecord& boat) {
  json trail = json::array();
  for (const auto& point : boat.trail) trail.push_back({number(point.x_m), number(point.y_m), toString(point.mode)});
  return trail;
}

// The fleet table's row of one boat: its own status and the server's view of it.
json boatRow(const std::string& name, const BoatRecord& boat, const ClockMap& clock) {
  json row = {{"boat_id", name}, {"age_s", clock.age(boat.last_seen_host_s)}};
  row["pose"] = boat.pose ? poseJson(*boat.pose, clock) : json(nullptr);
  if (boat.status) {
    const auto& s = *boat.status;
    const DisplayMode mode = displayMode(s.mode, s.gnss_quality);
    row["mode"] = toString(mode);
    row["gnss_quality"] = s.gnss_quality;
    row["uploads_sent"] = s.uploads_sent;
    row["corrections_applied"] = s.corrections_applied;
    row["corrections_refused"] = s.corrections_refused;
    row["last_correction"] = {{"age_s", numberOrNone(s.last_correction_age_s)},
                              {"latency_ms", numberOrNone(s.last_correction_latency_ms)},
                              {"shift_m", numberOrNone(s.last_correction_shift_m)}};
    row["map_version"] = s.map_version;
    row["tiles_held"] = s.tiles_held;
    row["sensor_faults"] = s.sensor_faults;
    row["status_age_s"] = clock.age(boat.status_host_s);
  } else if (boat.pose) {
    row["mode"] = toString(boat.pose->mode);
  }
  if (boat.pose && boat.trail.size() >= 2) {
    const auto& a = boat.trail[boat.trail.size() - 2];
    const auto& b = boat.trail.back();
    const double dt_s = b.host_s - a.host_s;
    row["speed_mps"] = dt_s > 0.0 ? number(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / dt_s) : json(nullptr);
  } else {
    row["speed_mps"] = nullptr;
  }
  if (boat.fleet) {
    const auto& f = *boat.fleet;
    row["server"] = {{"requests", f.requests},
                     {"corrections_ok", f.corrections_ok},
                     {"corrections_not_ok", f.corrections_not_ok},
                     {"rejected", f.rejected},
                     {"last_status", dds::toString(static_cast<rivermap_msg_CorrectionStatus>(f.last_status))},
                     {"last_processing_ms", number(f.last_processing_ms)}};
  }
  if (!boat.corrections.empty()) row["last_answer"] = dds::toString(boat.corrections.back().status);
  return row;
}

}  // namespace

json fleetJson(const FleetView& view, const ClockMap& clock) {
  json boats = json::array();
  for (const auto& [name, boat] : view.boats()) {
    json row = boatRow(name, boat, clock);
    row["trail"] = trailJson(boat);
    boats.push_back(std::move(row));
  }
  return {{"boats", std::move(boats)}, {"samples_dropped", view.samplesDropped()}};
}

json serverJson(const FleetView& view, const ClockMap& clock) {
  const ServerRecord& server = view.server();
  json out = {{"seen", server.status.has_value()}, {"status_age_s", clock.age(server.status_host_s)}};
  if (server.status) {
    const auto& s = *server.status;
    out["server_id"] = dds::fromBounded(s.server_id);
    out["uptime_s"] = s.uptime_s;
    out["map_version"] = s.map_version;
    out["tiles_total"] = s.tiles_total;
    out["tiles_loaded"] = s.tiles_loaded;
    out["tile_memory_bytes"] = s.tile_memory_bytes;
    out["workers"] = s.workers;
    out["queue_depth"] = s.queue_depth;
    out["requests_answered"] = s.requests_answered;
    out["requests_rejected"] = s.requests_rejected;
    out["requests_busy"] = s.requests_busy;
    out["samples_wrong_partition"] = s.samples_wrong_partition;
    out["uploads_throttled"] = s.uploads_throttled;
    out["latency_p50_ms"] = number(s.latency_p50_ms);
    out["latency_p99_ms"] = number(s.latency_p99_ms);
    out["boats_seen"] = s.boats_seen;
  }
  json history = json::array();
  for (const auto& p : server.history)
    history.push_back({{"utc_s", clock.utc(p.host_s)},
                       {"answered_per_s", p.answered_per_s},
                       {"rejected_per_s", p.rejected_per_s},
                       {"busy_per_s", p.busy_per_s},
                       {"latency_p50_ms", number(p.latency_p50_ms)},
                       {"latency_p99_ms", number(p.latency_p99_ms)},
                       {"queue_depth", p.queue_depth}});
  out["history"] = std::move(history);
  return out;
}

std::optional<json> boatJson(const FleetView& view, const std::string& name, const ClockMap& clock) {
  const auto found = view.boats().find(name);
  if (found == view.boats().end()) return std::nullopt;
  const BoatRecord& boat = found->second;
  json out = boatRow(name, boat, clock);
  out["trail"] = trailJson(boat);
  json history = json::array();
  for (const auto& p : boat.history)
    history.push_back({{"utc_s", clock.utc(p.host_s)},
                       {"sigma_xy_m", number(p.sigma_xy_m)},
                       {"correction_shift_m", numberOrNone(p.correction_shift_m)},
                       {"correction_latency_ms", numberOrNone(p.correction_latency_ms)},
                       {"corrections_refused", p.corrections_refused}});
  out["history"] = std::move(history);
  json corrections = json::array();
  for (const auto& c : boat.corrections)
    corrections.push_back({{"utc_s", clock.utc(c.host_s)},
                           {"scan_stamp_utc_s", c.scan_stamp_s},
                           {"request_id", c.request_id},
                           {"status", dds::toString(c.status)},
                           {"reason", c.reason},
                           {"x_m", number(c.x_m)},
                           {"y_m", number(c.y_m)},
                           {"fitness_m", number(c.fitness_m)},
                           {"inlier_ratio", number(c.inlier_ratio)},
                           {"processing_ms", number(c.processing_ms)},
                           {"map_version", c.map_version}});
  out["corrections"] = std::move(corrections);
  return out;
}

json tilesJson(const FleetView& view, const map::MapManifest* manifest) {
  const CatalogRecord& catalog = view.catalog();
  json out = {{"map_id", catalog.map_id}, {"map_version", catalog.map_version}, {"tile_size_m", catalog.tile_size_m},
              {"from_server", catalog.host_s >= 0.0}};
  json tiles = json::array();
  for (const auto& t : catalog.tiles) {
    json tile = {{"ix", t.tile.ix},
                 {"iy", t.tile.iy},
                 {"version", t.tile.version},
                 {"points", t.point_count},
                 {"pcd_bytes", t.pcd_bytes},
                 {"bt_bytes", t.bt_bytes},
                 {"pcd_sha256", dds::fromBounded(t.pcd_sha256)}};
    const map::TileEntry* entry = manifest ? manifest->findTile({t.tile.ix, t.tile.iy}) : nullptr;
    tile["top_view"] = entry != nullptr;
    if (entry) tile["bounds_m"] = {entry->bounds_min_m.x(), entry->bounds_min_m.y(), entry->bounds_min_m.z(),
                                   entry->bounds_max_m.x(), entry->bounds_max_m.y(), entry->bounds_max_m.z()};
    tiles.push_back(std::move(tile));
  }
  out["tiles"] = std::move(tiles);
  if (manifest) {
    json passes = json::array();
    for (const auto& p : manifest->passes)
      passes.push_back({{"scenario", p.scenario}, {"pass", p.pass}, {"start_utc", p.start_utc}, {"trajectory", p.trajectory},
                        {"water_level_m", p.water_level_m}, {"water_level_source", p.water_level_source},
                        {"sweeps_used", p.sweeps_used}, {"gnss_fixed", p.gnss.fixed}});
    out["provenance"] = {{"map_version", manifest->map_version}, {"built_utc", manifest->built_utc},
                         {"band_z_m", {manifest->band.map_z_min_m, manifest->band.map_z_max_m}}, {"passes", std::move(passes)}};
  }
  return out;
}

json mapChangesJson(const FleetView& view, const ClockMap& clock) {
  const MapChangesRecord& record = view.mapChanges();
  json changes = json::array();
  for (const auto& c : record.changes) {
    json change = {{"state", c.state},
                   {"kind", c.kind},
                   {"voxels", c.voxels},
                   {"voxel_m", c.voxel_m},
                   {"min_m", {c.min_m[0], c.min_m[1], c.min_m[2]}},
                   {"max_m", {c.max_m[0], c.max_m[1], c.max_m[2]}},
                   {"boats", c.boats},
                   {"boat_count", c.boat_count},
                   {"days", c.days},
                   {"day_count", c.day_count},
                   {"first_seen_utc", c.first_seen_utc},
                   {"last_seen_utc", c.last_seen_utc},
                   {"votes_changed", c.votes_changed},
                   {"votes_same", c.votes_same}};
    if (c.state == "applied")
      change.update({{"map_version", c.applied_map_version}, {"applied_utc", c.applied_utc},
                     {"points_added", c.points_added}, {"points_removed", c.points_removed}});
    changes.push_back(std::move(change));
  }
  return {{"from_server", record.host_s >= 0.0},
          {"age_s", clock.age(record.host_s)},
          {"server_id", record.server_id},
          {"map_version", record.map_version},
          {"scans", {{"offered", record.scans_offered}, {"used", record.scans_used}, {"ignored", record.scans_ignored},
                     {"dropped", record.scans_dropped}, {"last_ignored_reason", record.last_ignored_reason}}},
          {"pending", record.pending},
          {"persistent", record.persistent},
          {"applied", record.applied},
          {"changes", std::move(changes)}};
}

json alertsJson(const AlertMonitor& alerts, const ClockMap& clock) {
  auto entry = [&](const Alert& a) {
    return json{{"kind", toString(a.kind)},
                {"boat", a.boat},
                {"message", a.message},
                {"raised_utc_s", clock.utc(a.raised_host_s)},
                {"cleared_utc_s", a.cleared_host_s < 0.0 ? json(nullptr) : json(clock.utc(a.cleared_host_s))}};
  };
  json active = json::array(), log = json::array();
  for (const auto& a : alerts.active()) active.push_back(entry(a));
  for (const auto& a : alerts.log()) log.push_back(entry(a));
  const auto& t = alerts.thresholds();
  return {{"active", std::move(active)},
          {"log", std::move(log)},
          {"thresholds", {{"server_silent_s", t.server_silent_s},
                          {"boat_silent_s", t.boat_silent_s},
                          {"correction_max_age_s", t.correction_max_age_s},
                          {"refused_max", t.refused_max},
                          {"refused_window_s", t.refused_window_s}}}};
}

json liveJson(const FleetView& view, const AlertMonitor& alerts, const ClockMap& clock, double since_host_s) {
  json boats = json::array();
  for (const auto& [name, boat] : view.boats())
    if (boat.last_seen_host_s > since_host_s) boats.push_back(boatRow(name, boat, clock));
  json server = serverJson(view, clock);
  server.erase("history");
  if (!view.server().history.empty()) {
    const auto& p = view.server().history.back();
    server["rates"] = {{"utc_s", clock.utc(p.host_s)}, {"answered_per_s", p.answered_per_s},
                       {"rejected_per_s", p.rejected_per_s}, {"busy_per_s", p.busy_per_s}};
  }
  json active = json::array();
  for (const auto& a : alerts.active())
    active.push_back({{"kind", toString(a.kind)}, {"boat", a.boat}, {"message", a.message},
                      {"raised_utc_s", clock.utc(a.raised_host_s)}});
  return {{"type", "live"}, {"utc_s", clock.utc(clock.now_host_s)}, {"boats", std::move(boats)},
          {"server", std::move(server)}, {"alerts", std::move(active)}};
}

}  // namespace rivermap::console
