#include "server/service/tile_prefetcher.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::service {

TilePrefetcher::TilePrefetcher(map_store::TileStore& store, TilePrefetchConfig config)
    : store_(store), config_(config), thread_([this] { run(); }) {}

TilePrefetcher::~TilePrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void TilePrefetcher::observe(const std::string& boat, double stamp_s, const Eigen::Vector2d& position_m) {
  if (config_.lookahead_s <= 0.0 || !position_m.allFinite() || !std::isfinite(stamp_s)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  Seen& seen = seen_[boat];
  const double dt = stamp_s - seen.stamp_s;
  const bool moving_on = seen.known && dt > 0.0 && dt <= config_.max_gap_s;
  Track track{position_m, position_m};
  if (moving_on) {
    Eigen::Vector2d ahead = (position_m - seen.position_m) / dt * config_.lookahead_s;
    if (ahead.norm() > config_.max_ahead_m) ahead *= config_.max_ahead_m / ahead.norm();
    track.to_m = position_m + ahead;
  }
  seen = Seen{true, stamp_s, position_m};
  pending_[boat] = track;
  wake_.notify_one();
}

TilePrefetchStats TilePrefetcher::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

bool TilePrefetcher::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.empty() && !walking_;
}

void TilePrefetcher::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || !pending_.empty(); });
    if (stopping_) return;
    const Track track = pending_.begin()->second;
    pending_.erase(pending_.begin());
    walking_ = true;
    lock.unlock();
    walk(track);
    lock.lock();
    walking_ = false;
    ++stats_.tracks;
  }
}

// Discs of the scan's reach every half reach along the track: every tile a scan from there could meet.
void TilePrefetcher::walk(const Track& track) {
  const double length_m = (track.to_m - track.from_m).norm();
  const double step_m = std::max(1.0, 0.5 * config_.reach_m);
  const int steps = static_cast<int>(std::ceil(length_m / step_m));
  std::size_t asked = 0;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d at = steps == 0 ? track.from_m : track.from_m + (track.to_m - track.from_m) * (static_cast<double>(k) / steps);
    asked += store_.tilesAround(at, config_.reach_m).size();  // a corrupt tile is left out (the request reports it)
  }
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.tiles_asked += asked;
}

}  // namespace rivermap::service
