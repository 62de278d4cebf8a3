#pragma once
// The MapChangeList sample (idl/rivermap/map_changes.idl) of the change monitor's list and the map's applied
// updates: what the server publishes for the console each time the monitor writes its list.
#include <string>
#include <vector>

#include "rivermap/map_changes.h"
#include "server/map_update/change_monitor.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::service {

/// Owns the buffers the sample points into: not copyable, and the sample lives as long as this.
class MapChangeMessage {
 public:
  /// Persistent changes, then pending ones (most voxels first), then the manifest's applied updates (newest
  /// first), the first kMaxListedChanges of them; the counts are of all.
  MapChangeMessage(const std::string& server_id, double stamp_s, const std::vector<map_update::MapChange>& changes,
                   const map_update::ChangeMonitorStats& stats, const map::MapManifest& manifest, double voxel_m);
  MapChangeMessage(const MapChangeMessage&) = delete;
  MapChangeMessage& operator=(const MapChangeMessage&) = delete;

  const rivermap_msg_MapChangeList& sample() const { return sample_; }

 private:
  rivermap_msg_MapChangeEntry& addEntry(const std::vector<std::string>& boats, const std::vector<std::string>& days);
  void point();  ///< the sequences at their storage, once everything is in

  rivermap_msg_MapChangeList sample_{};
  std::vector<rivermap_msg_MapChangeEntry> entries_;
  std::vector<std::vector<rivermap_msg_BoatId>> boats_;
  std::vector<std::vector<rivermap_msg_UtcDate>> days_;
};

}  // namespace rivermap::service
