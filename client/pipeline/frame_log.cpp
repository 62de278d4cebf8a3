#include "client/pipeline/frame_log.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "shared/core/input_error.hpp"
#include "shared/io/atomic_file.hpp"
#include "shared/io/text_fields.hpp"
#include "shared/registration/lmeds_icp.hpp"

namespace rivermap::pipeline {
namespace {

static_assert(positioning::kUnseenSigma == registration::kUnseenSigma, "one unseen sigma for both libraries");

constexpr const char* kHeader =
    "stamp_s,mode,points,sampled,correspondences,inliers,inlier_ratio,rmse_m,scale_m,iterations,"
    "degenerate_x,degenerate_y,degenerate_z,degenerate_roll,degenerate_pitch,degenerate_yaw,"
    "preprocess_ms,register_ms,map_ms,sigma_x_m,sigma_y_m,sigma_z_m,sigma_roll_rad,sigma_pitch_rad,sigma_yaw_rad,"
    "guess_sigma_m";
constexpr std::size_t kColumns = 26, kModeColumn = 1, kFirstDegenerateColumn = 10, kFirstSigmaColumn = 19,
                      kGuessSigmaColumn = 25;

const char* modeOf(const FrameLog& f) {
  return f.seeded_by_gnss ? "gnss" : f.float_guarded ? "float" : f.fix_refused ? "fix_refused" : "odometry";
}

/// Only the scan matching placed the sweep: not pulled towards a FIX, not matched again from FLOAT.
bool matchPlaced(std::string_view mode) { return mode == "odometry" || mode == "fix_refused"; }

/// What the match knew per axis: its marginal sigma where it saw the axis; where it held a degenerate axis at
/// the motion model's guess, the guess's sigma for a translation (a rotation held there adds nothing).
std::array<double, 6> sweepSigmas(const std::array<double, 6>& marginal, const std::array<bool, 6>& degenerate,
                                  double guess_sigma_m) {
  std::array<double, 6> sigma = marginal;
  for (std::size_t a = 0; a < 6; ++a)
    if (degenerate[a]) sigma[a] = a < 3 ? guess_sigma_m : 0.0;
  return sigma;
}

}  // namespace

void writeFrameLog(const std::filesystem::path& path, const PassOdometryResult& result) {
  io::AtomicFile log(path);
  log.stream() << kHeader << '\n';
  char line[640];
  for (const FrameLog& f : result.frames) {
    const auto& e = f.estimate;
    const auto& d = e.icp.degeneracy.axis_degenerate;
    const auto sigma = registration::marginalSigmas(e.icp.information);
    std::snprintf(line, sizeof(line),
                  "%.6f,%s,%zu,%zu,%zu,%zu,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%d,%d,%.3f,%.3f,%.3f,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g\n",
                  f.stamp_s, modeOf(f), e.preprocess.input, e.preprocess.sampled, e.icp.correspondences,
                  e.icp.inliers, e.icp.inlier_ratio, e.icp.rmse_m, e.icp.robust_scale_m, e.icp.iterations, d[0], d[1],
                  d[2], d[3], d[4], d[5], e.preprocess_ms, e.register_ms, e.map_ms, sigma[0], sigma[1], sigma[2],
                  sigma[3], sigma[4], sigma[5], e.guess_sigma_m);
    log.stream() << line;
  }
  log.commit();
}

std::vector<positioning::SweepMatchSigmas> matchSigmas(const PassOdometryResult& result) {
  std::vector<positioning::SweepMatchSigmas> sweeps;
  sweeps.reserve(result.frames.size());
  for (const FrameLog& f : result.frames)
    sweeps.push_back({f.estimate.matched && matchPlaced(modeOf(f)),
                      sweepSigmas(registration::marginalSigmas(f.estimate.icp.information),
                                  f.estimate.icp.degeneracy.axis_degenerate, f.estimate.guess_sigma_m)});
  return sweeps;
}

std::vector<positioning::SweepMatchSigmas> readMatchSigmas(const std::filesystem::path& path,
                                                           const positioning::OdometryTrajectory& odometry) {
  std::istringstream in(io::readFile(path));
  std::string line;
  const bool has_header = static_cast<bool>(std::getline(in, line));
  if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF from spreadsheets
  if (!has_header || line != kHeader)
    throw InputError(path.string() + ":1: expected the frame log's header (rivermap-odometry's per-frame CSV, with sigma columns)");
  std::vector<positioning::SweepMatchSigmas> sweeps;
  sweeps.reserve(odometry.size());
  for (std::size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (line.empty() || line == "\r") continue;
    const std::string where = path.string() + ":" + std::to_string(line_number);
    const auto fields = io::splitFields(line, ',');
    if (fields.size() != kColumns)
      throw InputError(where + ": expected " + std::to_string(kColumns) + " fields, got " + std::to_string(fields.size()));
    const std::size_t i = sweeps.size();
    const double stamp_s = io::parseDouble(fields[0], where, "stamp_s");
    if (i >= odometry.size() || std::abs(stamp_s - odometry[i].stamp_s) > 1e-4)
      throw InputError(where + ": field stamp_s: " + std::string(fields[0]) + " is not the odometry's frame " +
                       std::to_string(i) + " (the log must come from the same run)");
    positioning::SweepMatchSigmas sweep;
    static const char* kSigmas[6] = {"sigma_x_m", "sigma_y_m", "sigma_z_m", "sigma_roll_rad", "sigma_pitch_rad", "sigma_yaw_rad"};
    static const char* kFlags[6] = {"degenerate_x", "degenerate_y", "degenerate_z", "degenerate_roll", "degenerate_pitch", "degenerate_yaw"};
    std::array<double, 6> marginal{};
    std::array<bool, 6> degenerate{};
    for (std::size_t a = 0; a < 6; ++a) {
      marginal[a] = io::parseDouble(fields[kFirstSigmaColumn + a], where, kSigmas[a]);
      if (!(marginal[a] > 0.0)) throw InputError(where + ": field " + kSigmas[a] + ": must be positive");
      const long long flag = io::parseInteger(fields[kFirstDegenerateColumn + a], where, kFlags[a]);
      if (flag != 0 && flag != 1) throw InputError(where + ": field " + kFlags[a] + ": must be 0 or 1");
      degenerate[a] = flag == 1;
    }
    const double guess_sigma_m = io::parseDouble(fields[kGuessSigmaColumn], where, "guess_sigma_m");
    if (guess_sigma_m < 0.0) throw InputError(where + ": field guess_sigma_m: must not be negative");
    sweep.sigma = sweepSigmas(marginal, degenerate, guess_sigma_m);
    sweep.usable = matchPlaced(fields[kModeColumn]);
    sweeps.push_back(sweep);
  }
  if (sweeps.size() != odometry.size())
    throw InputError(path.string() + ": " + std::to_string(sweeps.size()) + " rows for " + std::to_string(odometry.size()) +
                     " odometry frames (the log must come from the same run)");
  return sweeps;
}

}  // namespace rivermap::pipeline
