#include "client/pipeline/odometry_start.hpp"

#include <algorithm>
#include <cmath>

#include "client/positioning/gnss_seed.hpp"

namespace rivermap::pipeline {

namespace {

constexpr double kFixStepSigma_m = 0.03;        ///< a step between two FIX-interpolated positions
constexpr double kSpeedSigma_mps = 0.1;         ///< RMC speed over ground
constexpr double kCrabAllowance_rad = 0.1;      ///< the bow may point ~6 deg off the course (a current)
constexpr double kNearestEpoch_s = 0.5;         ///< an RMC speed this close to the sweep describes it

/// The epoch nearest `stamp_s` with a speed over ground, within kNearestEpoch_s.
const positioning::GnssObservation* nearestWithSpeed(const std::vector<positioning::GnssObservation>& gnss, double stamp_s) {
  const positioning::GnssObservation* best = nullptr;
  for (const auto& o : gnss)
    if (std::isfinite(o.speed_mps) && std::abs(o.stamp_s - stamp_s) <= kNearestEpoch_s &&
        (!best || std::abs(o.stamp_s - stamp_s) < std::abs(best->stamp_s - stamp_s)))
      best = &o;
  return best;
}

/// The sensor's step from the receiver's speed and course: along the course in the map when the start knows
/// its heading, else along the boat's bow (the body x axis) in the sensor frame, the crab left to the sigma.
void motionFromSpeed(const positioning::GnssObservation& epoch, double period_s, const positioning::Extrinsics& extrinsics,
                     OdometryStart& start) {
  const double step_m = epoch.speed_mps * period_s;
  Eigen::Vector3d step_sensor = extrinsics.T_body_lidar.linear().transpose() * Eigen::Vector3d(step_m, 0.0, 0.0);
  if (!start.local_frame && std::isfinite(epoch.course_rad))
    step_sensor = start.T_map_lidar.linear().transpose() *
                  Eigen::Vector3d(step_m * std::cos(epoch.course_rad), step_m * std::sin(epoch.course_rad), 0.0);
  start.motion_per_sweep.translation() = step_sensor;
  const double along_m = kSpeedSigma_mps * period_s, across_m = kCrabAllowance_rad * step_m + along_m;
  const odometry::AxisSigmas unknown = odometry::MotionUncertainty{}.unknown;
  start.motion_sigma = odometry::AxisSigmas{along_m, across_m, kFixStepSigma_m, unknown[3], unknown[4], unknown[5]};
  start.motion_source = OdometryStart::MotionSource::kSpeedOverGround;
}

}  // namespace

std::optional<OdometryStart> findOdometryStart(const std::vector<double>& sweep_stamps_s, std::size_t first_frame,
                                               const std::vector<positioning::GnssObservation>& gnss,
                                               const positioning::Extrinsics& extrinsics, bool allow_local_frame,
                                               const positioning::SeedSettings& seed, std::optional<double> not_before) {
  const double not_before_s = not_before                           ? *not_before
                              : first_frame == 0                     ? -1e300
                              : first_frame < sweep_stamps_s.size() ? sweep_stamps_s[first_frame]
                                                                    : 1e300;
  OdometryStart start;
  double start_stamp_s = 0.0;
  const auto from_fix = positioning::startPoseFromFix(gnss, extrinsics, &start_stamp_s, not_before_s, not_before.has_value());
  if (!from_fix && !allow_local_frame) return std::nullopt;
  start.first_frame = std::min(first_frame, sweep_stamps_s.size());
  if (from_fix) {
    start.T_map_lidar = *from_fix;
    while (start.first_frame < sweep_stamps_s.size() && sweep_stamps_s[start.first_frame] < start_stamp_s) ++start.first_frame;
  } else {
    start.local_frame = true;  // the first sweep defines the (local) map frame
  }
  if (start.first_frame >= sweep_stamps_s.size()) return start;
  const double here_s = sweep_stamps_s[start.first_frame];
  const double period_s = start.first_frame + 1 < sweep_stamps_s.size() ? sweep_stamps_s[start.first_frame + 1] - here_s : 0.1;
  const Eigen::Matrix3d& R = start.T_map_lidar.linear();
  if (!start.local_frame) {
    const auto here = positioning::lidarPositionFromFix(gnss, here_s, R, extrinsics, seed);
    const auto next = positioning::lidarPositionFromFix(gnss, here_s + period_s, R, extrinsics, seed);
    if (here) start.T_map_lidar.translation() = *here;
    // A baseline from before a cover does not place a sweep after it.
    if (!here && !allow_local_frame) return std::nullopt;
    if (here && next) {
      start.motion_per_sweep.translation() = R.transpose() * (*next - *here);
      const odometry::AxisSigmas unknown = odometry::MotionUncertainty{}.unknown;
      start.motion_sigma = odometry::AxisSigmas{kFixStepSigma_m, kFixStepSigma_m, kFixStepSigma_m, unknown[3], unknown[4], unknown[5]};
      start.motion_source = OdometryStart::MotionSource::kFixTrack;
      return start;
    }
  }
  if (const auto* epoch = nearestWithSpeed(gnss, here_s)) motionFromSpeed(*epoch, period_s, extrinsics, start);
  return start;
}

}  // namespace rivermap::pipeline
