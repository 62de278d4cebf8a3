#pragma once
// Paper step 3, the offline trajectory for map building: T_map_lidar per LiDAR frame from the odometry and
// the RTK FIX epochs. Between two consecutive FIX epochs (a "gap": 0.2 s in open sky, longer under cover):
//  - short covers (a bridge: straight, tens of metres): the antenna position is interpolated linearly in time
//    between the FIX before and after (constant speed), the orientation comes from the odometry;
//  - long covers (an expressway: curved, hundreds of metres): the odometry's relative trajectory is run as a
//    traverse from the FIX before to the FIX after and adjusted to close on it (openTraverse below).
// The odometry's orientation reaches the map through the odom-to-map yaw ("azimuth") that the FIX epochs
// give around each gap: a 2D rigid fit of the odometry's antenna positions onto the FIX positions over
// azimuth_window_m of travel (paper step 2's baseline, made a least-squares fit over the window).
// FIX epochs flagged by rejectWrongFix are not used. Frames before the first or after the last FIX are dead
// reckoned with the odometry from it. Beyond the paper: adjustLeastSquares (least_squares_adjustment.hpp).
#include <vector>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"
#include "client/positioning/wrong_fix_rejection.hpp"
#include "shared/core/trajectory.hpp"

namespace rivermap::positioning {

struct OfflineSettings {
  double long_cover_min_m = 50.0;       ///< gaps with at least this odometry travel are long covers [m]
  double max_interpolation_deviation_m = 0.05;  ///< paperOfflineTrajectory traverses a short gap whose odometry
                                                ///< leaves the constant-speed chord by more [m]
  double azimuth_window_m = 15.0;       ///< FIX epochs within this travel before / after a gap give its azimuths [m]
  double min_azimuth_baseline_m = 2.0;  ///< a window spanning less gives no azimuth (the pass's fit is used) [m]
  bool reject_wrong_fix = true;         ///< leave out the FIX epochs rejectWrongFix flags
  WrongFixSettings wrong_fix;
};

enum class PoseSource { kOpenSky, kShortCover, kLongCover, kDeadReckoning };

struct OfflineResult {
  Trajectory poses;                 ///< T_map_lidar at each odometry frame's stamp
  std::vector<PoseSource> source;   ///< per frame: which rule placed it (kOpenSky: a FIX gap <= 0.5 s)
  std::vector<bool> rejected_fix;   ///< per observation: a FIX left out as wrong
};

/// Paper 3a on every gap: linear interpolation of the antenna position in time between the FIX epochs.
OfflineResult interpolateShortCovers(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                     const Extrinsics& extrinsics, const OfflineSettings& settings = {});

/// Paper 3b on every gap, the traverse of surveying between two known stations with known azimuths (a
/// connecting or link traverse; the paper's "open traverse", open as it is no loop), odometry legs as the
/// measured sides:
///  1. azimuths: at the start, the odom-to-map yaw fitted over the FIX epochs before the gap (the backsight);
///     at the end, over those after it (the foresight). Their difference is the angular misclosure, which
///     is distributed in proportion to the travelled distance (odometry yaw drift grows per metre), i.e.
///     each leg is turned by the yaw interpolated linearly in distance between the two window centres;
///  2. the legs are summed from the FIX before the gap; the misclosure at the FIX after it (dx, dy, dz) is
///     distributed by the compass (Bowditch) rule: each station moves by the misclosure times its
///     travelled distance from the start over the traverse's length.
/// Orientations: the odometry's, turned by the same interpolated yaw. No scale factor is estimated: the
/// compass rule absorbs a scale error along a near-straight traverse.
OfflineResult openTraverse(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                           const Extrinsics& extrinsics, const OfflineSettings& settings = {});

/// The paper's offline method: gaps shorter than long_cover_min_m interpolated, longer ones traversed; a
/// short gap that is not straight at constant speed (its odometry leaves the time-linear chord by more than
/// max_interpolation_deviation_m) is traversed too, since the paper's rule assumes it is.
OfflineResult paperOfflineTrajectory(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                     const Extrinsics& extrinsics, const OfflineSettings& settings = {});

}  // namespace rivermap::positioning
