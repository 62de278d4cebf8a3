#include "server/console/console_service.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "server/console/access_token.hpp"
#include "server/console/console_json.hpp"
#include "server/console/tile_top_view.hpp"
#include "shared/core/clocks.hpp"
#include "shared/map/map_folder.hpp"

namespace rivermap::console {

namespace {

ClockMap clockNow(double now_host_s) { return {now_host_s, utcSeconds() - steadySeconds()}; }

HttpReply jsonReply(const nlohmann::json& body) { return {200, "application/json", body.dump()}; }

}  // namespace

ConsoleService::ConsoleService(ConsoleSettings settings)
    : settings_(std::move(settings)),
      view_(settings_.trail_s),
      alerts_(settings_.alerts, steadySeconds()),
      reader_(settings_.domain, settings_.profile_xml, settings_.security_folder) {
  if (!settings_.map_folder.empty()) manifest_ = map::readMapFolder(settings_.map_folder);
  http_ = std::make_unique<HttpServer>(settings_.http, [this](const std::string& path) { return answer(path); });
}

ConsoleService::~ConsoleService() { http_.reset(); }

std::optional<HttpReply> ConsoleService::answer(const std::string& path) {
  if (path.rfind("/tiles/", 0) == 0) return topView(path);
  std::lock_guard<std::mutex> lock(mutex_);
  const ClockMap clock = clockNow(steadySeconds());
  if (path == "/api/fleet") return jsonReply(fleetJson(view_, clock));
  if (path == "/api/server") return jsonReply(serverJson(view_, clock));
  if (path == "/api/tiles") return jsonReply(tilesJson(view_, manifest_ ? &*manifest_ : nullptr));
  if (path == "/api/map_changes") return jsonReply(mapChangesJson(view_, clock));
  if (path == "/api/alerts") return jsonReply(alertsJson(alerts_, clock));
  constexpr std::string_view kBoats = "/api/boats/";
  if (path.rfind(kBoats, 0) == 0) {
    const std::string boat = decodeQueryValue(std::string_view(path).substr(kBoats.size()));
    if (auto json = boatJson(view_, boat, clock)) return jsonReply(*json);
    return HttpReply{404, "application/json", nlohmann::json{{"error", "no such boat: " + boat}}.dump()};
  }
  return std::nullopt;
}

// /tiles/<ix>_<iy>.png: the tile from above, drawn from the map folder's PCD once and kept.
std::optional<HttpReply> ConsoleService::topView(const std::string& path) {
  int ix = 0, iy = 0, consumed = 0;
  if (!manifest_ || std::sscanf(path.c_str(), "/tiles/%d_%d.png%n", &ix, &iy, &consumed) != 2 ||
      consumed != static_cast<int>(path.size()))
    return std::nullopt;
  const map::TileEntry* tile = manifest_->findTile({ix, iy});
  if (!tile) return std::nullopt;
  std::lock_guard<std::mutex> lock(top_view_mutex_);
  auto found = top_views_.find({ix, iy});
  if (found == top_views_.end()) {
    TopViewSettings draw;
    draw.z_low_m = manifest_->band.map_z_min_m;
    draw.z_high_m = manifest_->band.map_z_max_m;
    const Eigen::Vector2d origin_m(ix * manifest_->tile_size_m, iy * manifest_->tile_size_m);
    const auto points = map::readTilePoints(settings_.map_folder, *tile);
    found = top_views_.emplace(std::make_pair(ix, iy), renderTopViewPng(points, origin_m, manifest_->tile_size_m, draw)).first;
  }
  return HttpReply{200, "image/png", found->second};
}

void ConsoleService::push(double now_host_s) {
  std::string message;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message = liveJson(view_, alerts_, clockNow(now_host_s), last_push_host_s_).dump();
    last_push_host_s_ = now_host_s;
  }
  http_->broadcast(std::move(message));
}

void ConsoleService::run(const std::atomic<bool>& stop, const std::function<void(double)>& on_tick) {
  bool changed = false;
  while (!stop.load()) {
    reader_.wait(DDS_MSECS(20));
    const double now_s = steadySeconds();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      changed = reader_.takeInto(view_, now_s) > 0 || changed;
      changed = alerts_.evaluate(view_, now_s) || changed;
    }
    const double since_push_s = now_s - last_push_host_s_;
    if ((changed && since_push_s >= settings_.push_interval_s) || since_push_s >= 1.0) {
      push(now_s);
      changed = false;
    }
    if (on_tick) on_tick(now_s);
  }
}

}  // namespace rivermap::console
