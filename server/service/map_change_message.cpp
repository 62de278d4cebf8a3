#include "server/service/map_change_message.hpp"

#include <algorithm>

#include "server/map_update/change_list_json.hpp"
#include "shared/dds/message_conversions.hpp"

namespace rivermap::service {

namespace {

void copyBox(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m, rivermap_msg_MapChangeEntry& entry) {
  for (int a = 0; a < 3; ++a) {
    entry.min_m[a] = min_m(a);
    entry.max_m[a] = max_m(a);
  }
}

std::uint32_t count32(std::size_t n) { return static_cast<std::uint32_t>(std::min<std::size_t>(n, UINT32_MAX)); }

}  // namespace

MapChangeMessage::MapChangeMessage(const std::string& server_id, double stamp_s, const std::vector<map_update::MapChange>& changes,
                                   const map_update::ChangeMonitorStats& stats, const map::MapManifest& manifest, double voxel_m) {
  dds::copyBounded(sample_.server_id, server_id);
  sample_.stamp = dds::toStamp(stamp_s);
  sample_.map_version = static_cast<std::uint32_t>(stats.map_version);
  sample_.scans_offered = stats.offered;
  sample_.scans_used = stats.used;
  sample_.scans_ignored = stats.ignored;
  sample_.scans_dropped = stats.dropped;
  dds::copyBounded(sample_.last_ignored_reason, stats.last_ignored_reason);

  std::vector<const map_update::MapChange*> listed;
  for (const auto& change : changes) listed.push_back(&change);
  std::stable_sort(listed.begin(), listed.end(), [](const auto* a, const auto* b) {
    if (a->persistent != b->persistent) return a->persistent;
    return a->voxels.size() > b->voxels.size();
  });
  for (const auto* change : listed) ++(change->persistent ? sample_.persistent : sample_.pending);
  sample_.applied = count32(manifest.updates.size());

  const std::size_t room = rivermap_msg_kMaxListedChanges;
  entries_.reserve(std::min(room, listed.size() + manifest.updates.size()));
  for (const auto* change : listed) {
    if (entries_.size() == room) break;
    std::vector<std::string> days;
    for (const auto day : change->provenance.days) days.push_back(map_update::utcDate(day));
    auto& entry = addEntry(change->provenance.boats, days);
    entry.state = change->persistent ? rivermap_msg_CHANGE_PERSISTENT : rivermap_msg_CHANGE_PENDING;
    entry.kind = change->kind == map_update::ChangeKind::kAdded ? rivermap_msg_CHANGE_ADDED : rivermap_msg_CHANGE_REMOVED;
    entry.voxels = count32(change->voxels.size());
    entry.voxel_m = voxel_m;
    copyBox(change->min_m, change->max_m, entry);
    dds::copyBounded(entry.first_seen_utc, map_update::utcTime(change->provenance.first_seen_s));
    dds::copyBounded(entry.last_seen_utc, map_update::utcTime(change->provenance.last_seen_s));
    entry.votes_changed = change->provenance.voxel_votes_changed;
    entry.votes_same = change->provenance.voxel_votes_same;
  }
  for (auto update = manifest.updates.rbegin(); update != manifest.updates.rend() && entries_.size() < room; ++update) {
    auto& entry = addEntry(update->boats, update->days);
    entry.state = rivermap_msg_CHANGE_APPLIED;
    entry.kind = update->kind == "removed" ? rivermap_msg_CHANGE_REMOVED : rivermap_msg_CHANGE_ADDED;
    entry.voxels = count32(update->voxels);
    entry.voxel_m = update->voxel_m;
    copyBox(update->min_m, update->max_m, entry);
    dds::copyBounded(entry.first_seen_utc, update->first_seen_utc);
    dds::copyBounded(entry.last_seen_utc, update->last_seen_utc);
    entry.votes_changed = update->votes_changed;
    entry.votes_same = update->votes_same;
    entry.applied_map_version = static_cast<std::uint32_t>(update->map_version);
    dds::copyBounded(entry.applied_utc, update->applied_utc);
    entry.points_added = count32(update->points_added);
    entry.points_removed = count32(update->points_removed);
  }
  point();
}

rivermap_msg_MapChangeEntry& MapChangeMessage::addEntry(const std::vector<std::string>& boats, const std::vector<std::string>& days) {
  const std::size_t bound = rivermap_msg_kMaxChangeBoats;
  auto& boat_ids = boats_.emplace_back(std::min(bound, boats.size()));
  for (std::size_t i = 0; i < boat_ids.size(); ++i) dds::copyBounded(boat_ids[i], boats[i]);
  auto& dates = days_.emplace_back(std::min(bound, days.size()));
  for (std::size_t i = 0; i < dates.size(); ++i) dds::copyBounded(dates[i], days[i]);
  auto& entry = entries_.emplace_back();
  entry = rivermap_msg_MapChangeEntry{};
  entry.boat_count = count32(boats.size());
  entry.day_count = count32(days.size());
  return entry;
}

void MapChangeMessage::point() {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    auto& entry = entries_[i];
    entry.boats._buffer = boats_[i].data();
    entry.boats._length = entry.boats._maximum = static_cast<std::uint32_t>(boats_[i].size());
    entry.days._buffer = days_[i].data();
    entry.days._length = entry.days._maximum = static_cast<std::uint32_t>(days_[i].size());
  }
  sample_.changes._buffer = entries_.data();
  sample_.changes._length = sample_.changes._maximum = static_cast<std::uint32_t>(entries_.size());
}

}  // namespace rivermap::service
