#include "shared/systemd/notifier.hpp"

#include <systemd/sd-daemon.h>

namespace rivermap::systemd {

Notifier::Notifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) interval_s_ = 1e-6 * static_cast<double>(usec);
}

void Notifier::ready(const std::string& status) { sd_notifyf(0, "READY=1\nSTATUS=%s", status.c_str()); }

void Notifier::alive(double now_host_s) {
  if (interval_s_ <= 0.0 || now_host_s - last_s_ < 0.5 * interval_s_) return;
  sd_notify(0, "WATCHDOG=1");
  last_s_ = now_host_s;
}

void Notifier::status(const std::string& text) { sd_notifyf(0, "STATUS=%s", text.c_str()); }

void Notifier::stopping() { sd_notify(0, "STOPPING=1"); }

}  // namespace rivermap::systemd
