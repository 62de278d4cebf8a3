#pragma once
// Telling systemd how a service is (sd_notify, libsystemd): ready once running, alive at the watchdog's
// interval (a loop that hangs stops sending and systemd restarts the service), a one-line status, stopping.
// Outside systemd (no NOTIFY_SOCKET) every call does nothing.
#include <string>

namespace rivermap::systemd {

class Notifier {
 public:
  Notifier();
  void ready(const std::string& status);
  /// Call from the main loop as often as it likes: sends WATCHDOG=1 at half the configured interval.
  void alive(double now_host_s);
  void status(const std::string& text);
  void stopping();
  bool watchdogEnabled() const { return interval_s_ > 0.0; }

 private:
  double interval_s_ = 0.0, last_s_ = -1e300;
};

}  // namespace rivermap::systemd
