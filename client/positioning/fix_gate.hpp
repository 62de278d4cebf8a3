#pragma once
// Online wrong-FIX gate for the GNSS/SLAM odometry. An RTK fix with a wrong integer ambiguity reports FIX
// sigmas but sits 0.3-1.2 m off for seconds. The odometry, seeded by the FIX and pulled towards it, follows
// it (along a monotonous bank nothing in the scan pulls back), and so does the local map; the offline
// rejection then sees no disagreement, because the odometry it compares with has moved too.
// Such a fix starts with a jump: the FIX track moves more in a few tenths of a second than a boat can
// accelerate. The gate judges the FIX track by its own kinematics (the second difference of the track over
// two windows: a jump is an acceleration no boat has), never by the odometry's motion, so an odometry that
// is stuck or slow (a start from rest with a degenerate forward axis) cannot make good fixes look wrong. It
// refuses FIX from a jump on, and takes it again when
//  - its offset from the odometry is back where it was before the jump, or the jump is undone by one the
//    other way (the wrong fix has ended), or
//  - the refusal has lasted max_refuse_s (then it was the odometry that was off; the caller re-anchors).
// A refused sweep is a sweep without FIX for the caller, so the FIX after a refusal re-anchors the odom frame
// as after a cover.
#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <optional>

namespace rivermap::positioning {

struct FixGateSettings {
  /// Second difference of the FIX track over two windows that refuses [m]: with 0.3 s windows, 0.15 m is an
  /// acceleration of 1.7 m/s^2 (boats: at most about 0.5), about 7 sigmas of RTK noise.
  double jump_m = 0.15;
  std::size_t window_sweeps = 3;  ///< a jump between two FIX epochs (5 Hz) spreads over the sweeps between them
  double drift_per_s = 0.01;      ///< the odometry's drift allowed for while refusing [m/s]
  double max_refuse_s = 8.0;      ///< the longest refusal (wrong fixes last seconds: 2-6 s in the simulator) [s]
};

class FixGate {
 public:
  explicit FixGate(const FixGateSettings& settings = {}) : settings_(settings) {}

  /// One sweep with a FIX-derived LiDAR position. `predicted_map`: the odometry's position for this sweep (map
  /// frame), the reference a refusal ends against. `continuous`: FIX was used up to the last second (a FIX
  /// after a gap re-anchors instead; its track starts again). Returns whether the FIX may seed and pull this
  /// sweep.
  bool accept(double stamp_s, const Eigen::Vector3d& fix_map, const Eigen::Vector3d& predicted_map, bool continuous);
  /// A sweep without FIX: the FIX track restarts (a refusal still ends only as accept() decides).
  void noFix() { track_.clear(); }
  bool refusing() const { return refusing_; }

 private:
  struct TrackPoint {
    double stamp_s;
    Eigen::Vector2d p;
  };
  /// The newest FIX position against its extrapolation from the window before: nullopt until the track is
  /// two windows long. `span` sweeps back from the newest (the whole window, or one sweep).
  std::optional<Eigen::Vector2d> deviation(std::size_t span) const;
  void startTrack(const TrackPoint& point) {
    track_.clear();
    track_.push_back(point);
  }

  FixGateSettings settings_;
  std::deque<TrackPoint> track_;  ///< the FIX track of the current run, the last 2 windows + 1 sweeps
  bool refusing_ = false;
  double refused_since_s_ = 0.0;
  Eigen::Vector2d reference_ = Eigen::Vector2d::Zero();  ///< FIX minus odometry before that jump [m]
};

}  // namespace rivermap::positioning
