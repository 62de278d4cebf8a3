#pragma once
// The console's alerts: conditions on the fleet view, judged on every evaluation. An alert is raised when its
// condition starts and cleared when it ends; the active ones show as the page's banner, every one (with its
// times) in the alert list. docs/console.md lists the conditions and their thresholds.
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "server/console/fleet_view.hpp"

namespace rivermap::console {

struct AlertThresholds {
  double server_silent_s = 2.5;        ///< no ServerStatus (1 Hz) for this long: "server gone"
  double startup_grace_s = 5.0;        ///< no server seen at all this long after the console started: "server gone"
  double boat_silent_s = 5.0;          ///< no sample of a boat for this long: "boat lost"
  double correction_max_age_s = 60.0;  ///< a boat on odometry with no applied correction this long
  std::uint32_t refused_max = 3;       ///< this many corrections refused ...
  double refused_window_s = 60.0;      ///< ... within this window: "corrections refused repeatedly"
};

enum class AlertKind { kServerGone, kBoatLost, kNoCorrection, kCorrectionsRefused, kOldMapVersion };
const char* toString(AlertKind kind);

struct Alert {
  AlertKind kind = AlertKind::kServerGone;
  std::string boat;  ///< empty for the server's alerts
  std::string message;
  double raised_host_s = 0.0;
  double cleared_host_s = -1.0;  ///< negative while active
};

class AlertMonitor {
 public:
  static constexpr std::size_t kMaxLog = 500;

  AlertMonitor(AlertThresholds thresholds, double started_host_s) : thresholds_(thresholds), started_host_s_(started_host_s) {}

  /// Raises and clears alerts from the view as it is at now_host_s. Returns true when any alert was raised or cleared.
  bool evaluate(const FleetView& view, double now_host_s);

  /// The active alerts, oldest first.
  std::vector<Alert> active() const;
  /// Every alert raised, cleared or not, newest last (at most kMaxLog).
  const std::deque<Alert>& log() const { return log_; }
  const AlertThresholds& thresholds() const { return thresholds_; }

 private:
  using Key = std::pair<AlertKind, std::string>;
  void judgeServer(const FleetView& view, double now_host_s, std::map<Key, std::string>& raised) const;
  void judgeBoat(const std::string& name, const BoatRecord& boat, const FleetView& view, double now_host_s,
                 std::map<Key, std::string>& raised) const;

  AlertThresholds thresholds_;
  double started_host_s_;
  struct ActiveAlert {
    Alert alert;
    std::size_t sequence = 0;  ///< its entry in log_ is log_[sequence - log_dropped_], unless dropped
  };
  std::map<Key, ActiveAlert> active_;
  std::deque<Alert> log_;
  std::size_t log_dropped_ = 0;  ///< entries popped off the front of log_
};

}  // namespace rivermap::console
