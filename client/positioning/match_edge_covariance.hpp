#pragma once
// The odometry edges' covariance from the scan matching itself, for the least squares
// (least_squares_adjustment.hpp, added there to the drift per metre that its sigmas model): each sweep's match
// measured its pose against the local map to the ICP's marginal sigmas, sharp across a bank, loose along a
// bare one; along what it could not see at all it held the motion model's guess, known to the guess's sigma.
// The edge from sweep i to sweep i + 1 takes sweep i + 1's sigmas, per axis of the sensor frame (the two
// sweeps' frames differ by a tenth of a second of turn, ignored), times `sigma_scale`, for x, y and yaw only:
// the water (the level prior and plane) holds height, roll and pitch, which the match's own sigmas leave
// loose (1.5 cm of height per sweep on tiny where the pose holds 1 cm; adding them made the adjusted heights
// worse, 0.025 -> 0.027 m median on tiny's five easy worlds). Sweeps whose pose is not the match's (seeded with a FIX and pulled towards it, matched again
// from FLOAT, not matched) add nothing, and their edge keeps the settings' sigmas alone.
#include <array>
#include <vector>

#include "client/positioning/least_squares_adjustment.hpp"

namespace rivermap::positioning {

struct SweepMatchSigmas {
  bool usable = false;           ///< the sweep's pose is its match's
  /// x, y, z [m], roll, pitch, yaw [rad], sensor frame: the match's marginal sigmas
  /// (registration::marginalSigmas; kUnseenSigma where it saw nothing), or for an axis it held at the motion
  /// model's guess (degenerate), the guess's sigma.
  std::array<double, 6> sigma{};
};
constexpr double kUnseenSigma = 1e3;  ///< registration::kUnseenSigma (positioning does not depend on registration)

/// The ICP's sigmas treat the correspondences as independent; against the truth, the edges' errors under
/// the canal's cover were 1.3-1.9 times them (docs/odometry.md, "Edge covariance").
constexpr double kMatchSigmaScale = 2.0;

/// Indexed like the odometry frames: `sweeps[i]` is frame i's match.
EdgeCovariance matchEdgeCovariance(std::vector<SweepMatchSigmas> sweeps, double sigma_scale = kMatchSigmaScale);

}  // namespace rivermap::positioning
