#include "client/positioning/fix_gate.hpp"

#include <algorithm>

namespace rivermap::positioning {

Eigen::Vector2d FixGate::windowSum() const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& s : steps_) sum += s;
  return sum;
}

void FixGate::noFix() {
  last_fix_.reset();
  steps_.clear();
  next_step_ = 0;
}

bool FixGate::accept(double stamp_s, const Eigen::Vector3d& fix_map, const Eigen::Vector3d& predicted_map,
                     const Eigen::Vector3d& previous_map, bool continuous) {
  const Eigen::Vector2d fix = fix_map.head<2>();
  const Eigen::Vector2d offset = fix - predicted_map.head<2>();
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
  if (last_fix_) {
    step = (fix - *last_fix_) - (predicted_map - previous_map).head<2>();
    const std::size_t window = std::max<std::size_t>(settings_.window_sweeps, 1);
    if (steps_.size() < window) steps_.push_back(step);
    else steps_[next_step_] = step;
    next_step_ = (next_step_ + 1) % window;
  }
  last_fix_ = fix;
  const Eigen::Vector2d jump = windowSum();

  if (!refusing_) {
    if (!continuous || jump.norm() <= settings_.jump_m) return true;
    refusing_ = true;
    refused_since_s_ = stamp_s;
    reference_ = offset - jump;
    steps_.clear();  // the jump back is measured from here
    next_step_ = 0;
    return false;
  }
  const double refused_s = stamp_s - refused_since_s_;
  const Eigen::Vector2d deviation = offset - reference_;
  const bool back = deviation.norm() <= settings_.jump_m + settings_.drift_per_s * refused_s;
  // A jump back: the FIX moved against the motion model again and took at least half the deviation away.
  const bool undone = jump.norm() > settings_.jump_m && deviation.norm() < 0.5 * (deviation - jump).norm();
  // Only once the FIX has stopped jumping: the sweep between two epochs sees the jump back half done.
  const bool settled = step.norm() <= 0.5 * settings_.jump_m;
  if ((settled && (back || undone)) || refused_s > settings_.max_refuse_s) {
    refusing_ = false;
    steps_.clear();
    next_step_ = 0;
    return true;
  }
  return false;
}

}  // namespace rivermap::positioning
