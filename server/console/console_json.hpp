#pragma once
// The console's views as JSON: the HTTP API (/api/fleet, /api/server, /api/boats/<id>, /api/tiles, /api/map_changes,
// /api/alerts)
// and the WebSocket's live messages. docs/console.md documents every field. Ages are seconds before `now`;
// times shown to people are UTC seconds (host time + ClockMap's offset).
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "server/console/alert_monitor.hpp"
#include "server/console/fleet_view.hpp"

namespace rivermap::map {
struct MapManifest;
}

namespace rivermap::console {

/// Steady host seconds to UTC seconds, fixed when the snapshot is taken.
struct ClockMap {
  double now_host_s = 0.0;
  double utc_minus_host_s = 0.0;
  double utc(double host_s) const { return host_s + utc_minus_host_s; }
  double age(double host_s) const { return host_s < 0.0 ? -1.0 : now_host_s - host_s; }
};

nlohmann::json fleetJson(const FleetView& view, const ClockMap& clock);
nlohmann::json serverJson(const FleetView& view, const ClockMap& clock);
/// nullopt when the console has seen no sample of the boat.
std::optional<nlohmann::json> boatJson(const FleetView& view, const std::string& boat, const ClockMap& clock);
/// The catalog the server publishes, with each tile's provenance from the map folder when the console has it.
nlohmann::json tilesJson(const FleetView& view, const map::MapManifest* manifest);
/// The server's list of the map's pending, persistent and applied changes (rivermap/map_changes).
nlohmann::json mapChangesJson(const FleetView& view, const ClockMap& clock);
nlohmann::json alertsJson(const AlertMonitor& alerts, const ClockMap& clock);

/// One WebSocket message: the poses that changed since `since_host_s`, the server's state and the active alerts.
nlohmann::json liveJson(const FleetView& view, const AlertMonitor& alerts, const ClockMap& clock, double since_host_s);

}  // namespace rivermap::console
