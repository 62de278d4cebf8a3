#include "server/console/alert_monitor.hpp"

#include <algorithm>
#include <cstdio>

namespace rivermap::console {

namespace {

std::string format(const char* pattern, double value) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

// Corrections this boat refused within the window: the counter now minus the counter at the window's start.
std::uint32_t refusedWithin(const BoatRecord& boat, double since_host_s) {
  if (boat.history.empty()) return 0;
  std::uint32_t before = boat.history.front().corrections_refused;
  for (const auto& point : boat.history) {
    if (point.host_s > since_host_s) break;
    before = point.corrections_refused;
  }
  const std::uint32_t now = boat.history.back().corrections_refused;
  return now >= before ? now - before : 0;  // a restarted boat counts from zero again
}

}  // namespace

const char* toString(AlertKind kind) {
  switch (kind) {
    case AlertKind::kServerGone: return "server_gone";
    case AlertKind::kBoatLost: return "boat_lost";
    case AlertKind::kNoCorrection: return "no_correction";
    case AlertKind::kCorrectionsRefused: return "corrections_refused";
    case AlertKind::kOldMapVersion: return "old_map_version";
  }
  return "unknown";
}

void AlertMonitor::judgeServer(const FleetView& view, double now_host_s, std::map<Key, std::string>& raised) const {
  const ServerRecord& server = view.server();
  if (!server.status) {
    if (now_host_s - started_host_s_ > thresholds_.startup_grace_s)
      raised[{AlertKind::kServerGone, ""}] = "no shore server seen since the console started";
    return;
  }
  const double silent_s = now_host_s - server.status_host_s;
  if (silent_s > thresholds_.server_silent_s)
    raised[{AlertKind::kServerGone, ""}] = format("server gone: no server status for %.1f s", silent_s);
}

void AlertMonitor::judgeBoat(const std::string& name, const BoatRecord& boat, const FleetView& view, double now_host_s,
                             std::map<Key, std::string>& raised) const {
  const double silent_s = now_host_s - boat.last_seen_host_s;
  const bool lost_mode = (boat.pose && boat.pose->mode == DisplayMode::kLost) ||
                         (boat.status && boat.status->mode == rivermap_msg_MODE_LOST);
  if (silent_s > thresholds_.boat_silent_s)
    raised[{AlertKind::kBoatLost, name}] = name + format(" lost: silent for %.0f s", silent_s);
  else if (lost_mode)
    raised[{AlertKind::kBoatLost, name}] = name + " lost: neither LiDAR nor GNSS places it";
  if (!boat.status) return;
  const auto& status = *boat.status;
  if (status.mode == rivermap_msg_MODE_INDOOR && view.server().status) {
    const double since_start_s = now_host_s - started_host_s_;
    const double age_s = status.last_correction_age_s >= 0.0 ? status.last_correction_age_s + (now_host_s - boat.status_host_s)
                                                            : since_start_s;
    if (age_s > thresholds_.correction_max_age_s)
      raised[{AlertKind::kNoCorrection, name}] = name + format(" on odometry with no correction for %.0f s", age_s);
  }
  const std::uint32_t refused = refusedWithin(boat, now_host_s - thresholds_.refused_window_s);
  if (refused >= thresholds_.refused_max)
    raised[{AlertKind::kCorrectionsRefused, name}] =
        name + " refused " + std::to_string(refused) + format(" corrections in %.0f s", thresholds_.refused_window_s);
  const std::uint32_t current = view.server().status ? view.server().status->map_version : view.catalog().map_version;
  if (status.map_version > 0 && current > 0 && status.map_version < current)
    raised[{AlertKind::kOldMapVersion, name}] =
        name + " holds map version " + std::to_string(status.map_version) + ", the server has " + std::to_string(current);
}

bool AlertMonitor::evaluate(const FleetView& view, double now_host_s) {
  std::map<Key, std::string> raised;
  judgeServer(view, now_host_s, raised);
  for (const auto& [name, boat] : view.boats()) judgeBoat(name, boat, view, now_host_s, raised);

  bool changed = false;
  for (auto it = active_.begin(); it != active_.end();) {
    if (raised.count(it->first)) {
      it->second.alert.message = raised[it->first];  // keeps its raised time; the text follows (ages grow)
      ++it;
      continue;
    }
    if (it->second.sequence >= log_dropped_) log_[it->second.sequence - log_dropped_].cleared_host_s = now_host_s;
    it = active_.erase(it);
    changed = true;
  }
  for (const auto& [key, message] : raised) {
    if (active_.count(key)) continue;
    Alert alert{key.first, key.second, message, now_host_s, -1.0};
    active_[key] = {alert, log_dropped_ + log_.size()};
    log_.push_back(std::move(alert));
    if (log_.size() > kMaxLog) {
      log_.pop_front();
      ++log_dropped_;
    }
    changed = true;
  }
  return changed;
}

std::vector<Alert> AlertMonitor::active() const {
  std::vector<Alert> alerts;
  for (const auto& [key, entry] : active_) alerts.push_back(entry.alert);
  std::sort(alerts.begin(), alerts.end(), [](const Alert& a, const Alert& b) { return a.raised_host_s < b.raised_host_s; });
  return alerts;
}

}  // namespace rivermap::console
