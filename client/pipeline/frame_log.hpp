#pragma once
// The per-sweep log of a pass's odometry (CSV, one row per sweep; columns in docs/odometry.md): written by
// rivermap-odometry beside its trajectory, and read back for what the offline adjustment takes from the scan
// matching (each sweep's match sigmas), so that `--from-odometry` adjusts as the full run does.
#include <filesystem>
#include <vector>

#include "client/pipeline/pass_odometry.hpp"
#include "client/positioning/match_edge_covariance.hpp"

namespace rivermap::pipeline {

/// Writes the log atomically (a partial file never replaces a good one).
void writeFrameLog(const std::filesystem::path& path, const PassOdometryResult& result);

/// Per sweep of `result`: its match's marginal sigmas, usable where the pose is the match's.
std::vector<positioning::SweepMatchSigmas> matchSigmas(const PassOdometryResult& result);

/// The same from a log written by writeFrameLog, one entry per odometry frame: the log's rows must carry the
/// frames' stamps in order. Throws InputError naming the file, line and field otherwise.
std::vector<positioning::SweepMatchSigmas> readMatchSigmas(const std::filesystem::path& path,
                                                           const positioning::OdometryTrajectory& odometry);

}  // namespace rivermap::pipeline
