#pragma once
// The fused pose the boat hands to its autopilot (DDS BoatPose, NMEA 0183), once per placed sweep, and the
// outputs that take it.
#include <Eigen/Geometry>

namespace rivermap::onboard {

/// rivermap_msg_PositioningMode's values, so that outputs need not include the DDS types.
enum class BoatMode { kOutdoor = 0, kIndoor = 1, kLost = 2, kGnssOnly = 3, kInitializing = 4 };
const char* toString(BoatMode mode);

struct BoatPoseSample {
  double stamp_s = 0.0;  ///< UTC: the sweep's first firing (or the GNSS epoch's time in GNSS-only mode)
  Eigen::Isometry3d T_map_body = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();  ///< x y z roll pitch yaw
  BoatMode mode = BoatMode::kInitializing;
  int gnss_quality = 0;               ///< NMEA GGA quality of the last epoch
  double last_correction_age_s = -1;  ///< negative: none yet
  double latency_ms = 0.0;            ///< from the sweep's last packet to the pose
  double speed_mps = 0.0, course_rad = 0.0;  ///< over ground, map frame counter-clockwise from +x
};

class PoseOutput {
 public:
  virtual ~PoseOutput() = default;
  virtual void publish(const BoatPoseSample& pose) = 0;
};

}  // namespace rivermap::onboard
