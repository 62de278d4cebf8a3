#pragma once
// Online wrong-FIX gate for the GNSS/SLAM odometry. An RTK fix with a wrong integer ambiguity reports FIX
// sigmas but sits 0.3-1.2 m off for seconds. The odometry, seeded by the FIX and pulled towards it, follows
// it (along a monotonous bank nothing in the scan pulls back), and so does the local map; the offline
// rejection then sees no disagreement, because the odometry it compares with has moved too.
// Such a fix starts with a jump: the FIX moves more in a few tenths of a second than the boat can. The gate
// compares the FIX track's steps with the motion model's (the mean motion of the last second, so a single
// slipped match does not make a good FIX look wrong), refuses FIX from a jump on, and takes it again when
//  - its offset from the odometry is back where it was before the jump, or the jump is undone by one the
//    other way (the wrong fix has ended), or
//  - the refusal has lasted max_refuse_s (then it was the odometry that was off; the caller re-anchors).
// A refused sweep is a sweep without FIX for the caller, so the FIX after a refusal re-anchors the odom frame
// as after a cover.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

namespace rivermap::positioning {

struct FixGateSettings {
  double jump_m = 0.15;           ///< horizontal FIX motion beyond the motion model's, over the window, that refuses [m]
  std::size_t window_sweeps = 3;  ///< a jump between two FIX epochs (5 Hz) spreads over the sweeps between them
  double drift_per_s = 0.01;      ///< the odometry's drift allowed for while refusing [m/s]
  double max_refuse_s = 8.0;      ///< the longest refusal (wrong fixes last seconds: 2-6 s in the simulator) [s]
};

class FixGate {
 public:
  explicit FixGate(const FixGateSettings& settings = {}) : settings_(settings) {}

  /// One sweep with a FIX-derived LiDAR position. `predicted_map`: the motion model's position for this
  /// sweep; `previous_map`: the last sweep's decided position (all in the map frame). `continuous`: FIX was
  /// used up to the last second (a FIX after a gap re-anchors instead; there is no step to compare). Returns
  /// whether the FIX may seed and pull this sweep.
  bool accept(double stamp_s, const Eigen::Vector3d& fix_map, const Eigen::Vector3d& predicted_map,
              const Eigen::Vector3d& previous_map, bool continuous);
  /// A sweep without FIX: the FIX track restarts (a refusal still ends only as accept() decides).
  void noFix();
  bool refusing() const { return refusing_; }

 private:
  Eigen::Vector2d windowSum() const;

  FixGateSettings settings_;
  std::optional<Eigen::Vector2d> last_fix_;
  std::vector<Eigen::Vector2d> steps_;  ///< FIX step minus motion-model step, the last window_sweeps sweeps
  std::size_t next_step_ = 0;
  bool refusing_ = false;
  double refused_since_s_ = 0.0;
  Eigen::Vector2d reference_ = Eigen::Vector2d::Zero();  ///< FIX minus prediction before that jump [m]
};

}  // namespace rivermap::positioning
