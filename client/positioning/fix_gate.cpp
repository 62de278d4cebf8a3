#include "client/positioning/fix_gate.hpp"

#include <algorithm>

namespace rivermap::positioning {

std::optional<Eigen::Vector2d> FixGate::deviation(std::size_t span) const {
  const std::size_t w = std::max<std::size_t>(settings_.window_sweeps, 1);
  if (track_.size() < 2 * w + 1) return std::nullopt;
  const TrackPoint& newest = track_.back();
  const TrackPoint& middle = track_[track_.size() - 1 - w];
  const TrackPoint& oldest = track_[track_.size() - 1 - 2 * w];
  const TrackPoint& from = track_[track_.size() - 1 - std::min(span, w)];
  if (middle.stamp_s <= oldest.stamp_s) return std::nullopt;
  // Constant velocity over the window before the newest one, extrapolated over `span`.
  const Eigen::Vector2d velocity = (middle.p - oldest.p) / (middle.stamp_s - oldest.stamp_s);
  return (newest.p - from.p) - velocity * (newest.stamp_s - from.stamp_s);
}

bool FixGate::accept(double stamp_s, const Eigen::Vector3d& fix_map, const Eigen::Vector3d& predicted_map, bool continuous) {
  const TrackPoint point{stamp_s, fix_map.head<2>()};
  const std::size_t w = std::max<std::size_t>(settings_.window_sweeps, 1);
  if (!continuous) track_.clear();
  track_.push_back(point);
  while (track_.size() > 2 * w + 1) track_.pop_front();
  const Eigen::Vector2d offset = point.p - predicted_map.head<2>();
  const Eigen::Vector2d jump = deviation(w).value_or(Eigen::Vector2d::Zero());

  if (!refusing_) {
    if (jump.norm() <= settings_.jump_m) return true;
    refusing_ = true;
    refused_since_s_ = stamp_s;
    reference_ = offset - jump;
    startTrack(point);  // the jump back is measured on the track after the jump
    return false;
  }
  const double refused_s = stamp_s - refused_since_s_;
  const Eigen::Vector2d moved = offset - reference_;
  const bool back = moved.norm() <= settings_.jump_m + settings_.drift_per_s * refused_s;
  // A jump back: the FIX track jumped again and took at least half the deviation away.
  const bool undone = jump.norm() > settings_.jump_m && moved.norm() < 0.5 * (moved - jump).norm();
  // Only once the FIX has stopped jumping (the sweep between two epochs sees a jump half done) and its track
  // is long enough to tell.
  const auto step = deviation(1);
  const bool settled = step && step->norm() <= 0.5 * settings_.jump_m;
  if ((settled && (back || undone)) || refused_s > settings_.max_refuse_s) {
    refusing_ = false;
    startTrack(point);
    return true;
  }
  return false;
}

}  // namespace rivermap::positioning
