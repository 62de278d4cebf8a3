#pragma once
// The list of the map's pending and persistent changes as JSON (docs/service.md, "Map updates"): what the
// server writes to its --map-changes file, for operators and the console.
#include <string>
#include <vector>

#include "server/map_update/change_evidence.hpp"
#include "server/map_update/change_monitor.hpp"

namespace rivermap::map_update {

/// {"map_version", "scans": {...}, "changes": [{"state", "kind", "tiles", "min_m", "max_m", "voxels", "boats",
/// "days", "first_seen_utc", "last_seen_utc", "voxel_votes_changed", "voxel_votes_same"}, ...]}
std::string changeListJson(const std::vector<MapChange>& changes, const ChangeMonitorStats& stats, long long map_version,
                           double tile_size_m);

/// "YYYY-MM-DD" of a UTC day number (days since 1970-01-01).
std::string utcDate(std::int64_t day);
/// ISO 8601 UTC with milliseconds, e.g. "2023-08-30T10:15:00.250Z".
std::string utcTime(double stamp_s);

}  // namespace rivermap::map_update
