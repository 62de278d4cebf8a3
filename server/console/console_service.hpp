#pragma once
// rivermap-console's parts put together: the DDS reader filling the fleet view, the alert monitor, the HTTP
// API and page, and the WebSocket that pushes what changed (at most every push_interval_s, and at least once
// a second so that ages and alerts move on the page).
#include <dds/dds.h>

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "server/console/alert_monitor.hpp"
#include "server/console/console_reader.hpp"
#include "server/console/fleet_view.hpp"
#include "server/console/http_server.hpp"
#include "shared/map/map_manifest.hpp"

namespace rivermap::console {

struct ConsoleSettings {
  HttpSettings http;
  AlertThresholds alerts;
  std::filesystem::path map_folder;  ///< empty: tiles are listed from the catalog but not drawn
  dds_domainid_t domain = 0;
  std::string profile_xml;
  std::filesystem::path security_folder;  ///< the console's DDS Security identity; empty: plain
  double push_interval_s = 0.05;
  double trail_s = 300.0;
};

class ConsoleService {
 public:
  /// Throws InputError for a bad map folder, std::runtime_error when DDS or the listening socket fail.
  explicit ConsoleService(ConsoleSettings settings);
  ~ConsoleService();

  unsigned short port() const { return http_->port(); }
  /// Reads DDS and pushes updates until `stop` is set; calls on_tick(now_host_s) every loop (the watchdog).
  void run(const std::atomic<bool>& stop, const std::function<void(double)>& on_tick = {});

 private:
  std::optional<HttpReply> answer(const std::string& path);
  std::optional<HttpReply> topView(const std::string& path);
  void push(double now_host_s);

  ConsoleSettings settings_;
  std::optional<map::MapManifest> manifest_;
  std::mutex mutex_;  ///< guards view_ and alerts_ (DDS thread and HTTP thread)
  FleetView view_;
  AlertMonitor alerts_;
  double last_push_host_s_ = -1.0;
  std::mutex top_view_mutex_;
  std::map<std::pair<int, int>, std::string> top_views_;  ///< PNG per tile, drawn on first request
  ConsoleReader reader_;
  std::unique_ptr<HttpServer> http_;  ///< last: its thread calls answer(), so it goes first
};

}  // namespace rivermap::console
