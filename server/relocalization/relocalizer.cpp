#include "server/relocalization/relocalizer.hpp"

#include <algorithm>
#include <chrono>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

namespace rivermap::relocalization {

namespace {

using Clock = std::chrono::steady_clock;
using Vector6d = Eigen::Matrix<double, 6, 1>;
double msSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }
constexpr double kDeg = M_PI / 180.0;

std::string format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0, double e = 0) {
  char text[256];
  std::snprintf(text, sizeof(text), fmt, a, b, c, d, e);
  return text;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The map-frame convention (position error in the map, rotation about the map axes) against the ICP's
// sensor-frame right perturbation (T exp(delta)): v_map = R v_sensor, w_map = R w_sensor.
Matrix6d sensorToMap(const Eigen::Matrix3d& R) {
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

bool validCovariance(const Matrix6d& covariance) {
  if (!covariance.allFinite()) return false;
  for (int a = 0; a < 6; ++a)
    if (!(covariance(a, a) > 0.0)) return false;
  return (covariance - covariance.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * covariance.diagonal().maxCoeff();
}

const char* const kAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

// What the valley profile of a fine match says, scaled from its subset of points to the whole fine set.
struct ValleyReading {
  double evidence = 0.0;           ///< rise beside the minimum, points' worth
  double second_gap = 0.0;         ///< a second minimum costs this much more (inf: none)
  double shift_m = 0.0;            ///< how far the profile moved the ICP's answer
  double second_distance_m = 0.0;  ///< from the minimum to the second one
};

// Whether two poses are distinct solutions: farther apart than limit_m in x, y or turned by more than limit_rad.
bool apart(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double limit_m, double limit_rad) {
  const double turn = std::abs(std::remainder(yawOf(a.linear()) - yawOf(b.linear()), 2.0 * M_PI));
  return (a.translation().head<2>() - b.translation().head<2>()).norm() > limit_m || turn > limit_rad;
}

}  // namespace

const char* toString(RelocalizationStatus status) {
  switch (status) {
    case RelocalizationStatus::kOk: return "ok";
    case RelocalizationStatus::kDegenerate: return "degenerate";
    case RelocalizationStatus::kNoMap: return "no_map";
    case RelocalizationStatus::kFailed: return "failed";
  }
  return "unknown";
}

registration::IcpConfig defaultRelocalizationIcp() {
  registration::IcpConfig icp;
  icp.metric = registration::IcpMetric::kPointToPlane;
  icp.max_iterations = 8;
  icp.convergence_m = 2e-4;
  icp.min_scale_m = 0.02;  // map points are 0.1 m voxel centroids: a few cm of spread is the floor
  icp.remap_degenerate = false;
  return icp;
}

struct Relocalizer::Evaluation {
  std::size_t matched = 0, inliers = 0, planar = 0;
  double fitness_m = 0.0;
  double cost = 0.0;  ///< robust cost, tau = inlier_distance_m, in tau^2 units (as robustCost)
  Matrix6d information = Matrix6d::Zero();  ///< of the inliers, unweighted, sensor frame
  registration::DegeneracyReport degeneracy;
};

Relocalizer::Relocalizer(TileSource& tiles, const RelocalizerConfig& config)
    : tiles_(tiles), config_(config), selector_(config.scan), valley_(config.valley), coarse_(config.coarse), icp_(config.icp) {}

// Correspondences at the matched pose: inliers within a fixed distance, their point-to-plane information
// (point-to-point where the map has no plane) and the degeneracy of the planes.
Relocalizer::Evaluation Relocalizer::evaluate(const Eigen::Isometry3d& T) const {
  Evaluation e;
  const Eigen::Matrix3d R = T.linear();
  double sum2 = 0.0;
  registration::MapNeighbor neighbor;
  for (const auto& p : selector_.fine()) {
    const Eigen::Vector3d q = T * p;
    if (!tile_set_.nearest(q, neighbor)) continue;
    ++e.matched;
    const bool plane = !neighbor.normal.isZero();
    const double r = plane ? std::abs(neighbor.normal.dot(q - neighbor.point)) : (q - neighbor.point).norm();
    if (r > config_.inlier_distance_m) continue;
    ++e.inliers;
    sum2 += r * r;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() = R;
    J.rightCols<3>() = -R * skew(p);
    // Planes constrain their normal; a point without a plane (a ladder, a pipe, an edge) constrains all
    // three directions, and is what pins a revetment's along-bank direction.
    if (plane) {
      const Eigen::Matrix<double, 1, 6> Jn = neighbor.normal.transpose() * J;
      e.information += Jn.transpose() * Jn;
      ++e.planar;
    } else {
      e.information += J.transpose() * J;
    }
  }
  e.fitness_m = e.inliers ? std::sqrt(sum2 / static_cast<double>(e.inliers)) : 0.0;
  const double tau2 = config_.inlier_distance_m * config_.inlier_distance_m;
  e.cost = sum2 / tau2 + static_cast<double>(selector_.fine().size() - e.inliers);
  e.degeneracy = registration::analyzeDegeneracy(e.information, e.inliers, config_.icp.degeneracy);
  return e;
}

struct Relocalizer::FineMatch {
  Eigen::Isometry3d T_start = Eigen::Isometry3d::Identity();  ///< where the fine stage began (coarse peak or prior)
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  Evaluation evaluation;
  int iterations = 0;
  ValleyReading valley;
};

Relocalizer::FineMatch Relocalizer::refine(const Eigen::Isometry3d& guess, const std::array<double, 6>& prior_information, bool wide,
                                           int iterations) {
  registration::IcpConfig icp = config_.icp;
  icp.prior_information = prior_information;
  Eigen::Isometry3d start = guess;
  int done = 0;
  if (wide) {
    icp.min_scale_m = std::max(icp.min_scale_m, config_.wide_min_scale_m);
    icp.max_iterations = config_.wide_iterations;
    icp_.setConfig(icp);
    const registration::IcpResult coarse_fit = icp_.align(selector_.fine(), tile_set_, start);
    start = coarse_fit.T_map_sensor;
    done = coarse_fit.iterations;
    icp = config_.icp;
    icp.prior_information = prior_information;
  }
  if (iterations > 0) icp.max_iterations = iterations;
  icp_.setConfig(icp);
  const registration::IcpResult matched = icp_.align(selector_.fine(), tile_set_, start);
  FineMatch match;
  match.T_start = guess;
  match.T_map_sensor = matched.T_map_sensor;
  match.evaluation = evaluate(matched.T_map_sensor);
  match.iterations = done + matched.iterations;
  return match;
}

// The weakest direction of x, y and yaw (yaw scaled to metres as the degeneracy analysis does) in the
// information of the match, as a sensor-frame tangent (translation part of unit length or less).
Eigen::Matrix<double, 6, 1> Relocalizer::weakestDirection(const FineMatch& match) const {
  const Matrix6d& H = match.evaluation.information;
  const double scale = config_.icp.degeneracy.rotation_scale_m;
  Eigen::Matrix3d M;
  const int axes[3] = {0, 1, 5};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = H(axes[i], axes[j]) / ((i == 2 ? scale : 1.0) * (j == 2 ? scale : 1.0));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(M);
  const Eigen::Vector3d weakest = solver.eigenvectors().col(0);
  Vector6d direction = Vector6d::Zero();
  direction << weakest(0), weakest(1), 0.0, 0.0, 0.0, weakest(2) / scale;
  return direction;
}

const ValleyProfile& Relocalizer::alongValley(FineMatch& match, const std::array<double, 6>& pull) {
  const auto& fine = selector_.fine();
  profile_points_.clear();
  const std::size_t stride = std::max<std::size_t>(1, (fine.size() + config_.profile_points - 1) / std::max<std::size_t>(1, config_.profile_points));
  for (std::size_t i = 0; i < fine.size(); i += stride) profile_points_.push_back(fine[i]);
  const ValleyProfile& profile = valley_.profile(profile_points_, tile_set_, match.T_map_sensor, weakestDirection(match), pull);
  match.T_map_sensor = profile.T_best;
  match.evaluation = evaluate(profile.T_best);
  return profile;
}

// What the stages of one request hand each other: the request, what the earlier stages found, the answer so
// far and the result being filled in.
struct Relocalizer::Attempt {
  explicit Attempt(const RelocalizationRequest& request_) : request(request_), prior(request_.T_map_sensor_prior) {
    result.stamp_s = request.stamp_s;
    result.input_points = request.scan_sensor.size();
    result.T_map_sensor = prior;
    result.covariance = request.prior_covariance;
  }

  /// Decides the status: no later stage runs. Returns false, for stages to `return attempt.finish(...)`.
  bool finish(RelocalizationStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.timings.total_ms = msSince(start);
    return false;
  }

  /// A fine stage's start at a coarse peak (x, y, yaw): the prior's z, roll and pitch.
  Eigen::Isometry3d guessAt(const Eigen::Vector3d& peak_pose) const {
    Eigen::Isometry3d guess = prior;
    guess.linear() = Eigen::AngleAxisd(peak_pose.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_level;
    guess.translation() = Eigen::Vector3d(peak_pose.x(), peak_pose.y(), prior.translation().z());
    return guess;
  }

  const Clock::time_point start = Clock::now();
  const RelocalizationRequest& request;
  const Eigen::Isometry3d& prior;
  RelocalizationResult result;
  ScanSelectionCounts counts;
  // The window (gatherTiles): half widths x, y [m] (map axes) and yaw [rad] about the prior.
  Eigen::Vector3d window_half = Eigen::Vector3d::Zero();
  bool coarse = false;  ///< the window is wider than the fine stage's capture
  Eigen::Vector2d prior_xy_m = Eigen::Vector2d::Zero();
  // The prior in the fine stage's terms (weighPrior).
  double prior_yaw_rad = 0.0;
  Eigen::Matrix3d R_level = Eigen::Matrix3d::Identity();  ///< the prior's levelling (levellingOf)
  Matrix6d prior_information = Matrix6d::Zero();          ///< sensor frame
  std::array<double, 6> pull{};                           ///< the ICP's and the profile's pull per sensor axis
  double valley_per_point = 1.0;                          ///< fine points per profile point
  CoarsePeak peak;  ///< the best coarse peak (searchCoarse)
  FineMatch best;   ///< the answer so far
};

// The stages in the order of docs/relocalization.md; the first one that decides the status ends the request.
RelocalizationResult Relocalizer::relocalize(const RelocalizationRequest& request) {
  Attempt attempt(request);
  if (!checkRequest(attempt) || !gatherTiles(attempt) || !checkBand(attempt)) return attempt.result;  // 1. checks, band
  weighPrior(attempt);
  const bool overlaps = attempt.coarse ? searchCoarse(attempt) : scoreAtPrior(attempt);  // 2. coarse search
  if (!overlaps) return attempt.result;
  const Eigen::Isometry3d T_start = attempt.coarse ? attempt.guessAt(attempt.peak.pose) : attempt.prior;
  attempt.best = registerFine(attempt, T_start);                              // 3, 4. fine registration, valley profile
  if (attempt.coarse && !checkDistinctPeaks(attempt)) return attempt.result;  // 5. distinct peaks
  reportMatch(attempt);                                                       // 6. verdict
  judgeMatch(attempt);
  return attempt.result;
}

// Checks: a prior that is no rigid transform, or a covariance that is none, is refused before anything runs;
// then the scan selection at the prior (scan_selection); a scan without one valid point is refused.
bool Relocalizer::checkRequest(Attempt& attempt) {
  const Eigen::Isometry3d& prior = attempt.prior;
  if (!prior.matrix().allFinite() || !prior.linear().isUnitary(1e-6))
    return attempt.finish(RelocalizationStatus::kFailed, "invalid prior: T_map_sensor is not a finite rigid transform");
  if (!validCovariance(attempt.request.prior_covariance))
    return attempt.finish(RelocalizationStatus::kFailed, "invalid prior covariance: not finite, symmetric with a positive diagonal");
  const auto& geometry = tiles_.geometry();
  attempt.counts = selector_.select(attempt.request.scan_sensor, prior, geometry.band_min_z_m, geometry.band_max_z_m);
  const ScanSelectionCounts& counts = attempt.counts;
  attempt.result.invalid_points = counts.invalid;
  attempt.result.band_points = counts.band;
  attempt.result.fine_points = counts.fine;
  if (counts.valid == 0)
    return attempt.finish(RelocalizationStatus::kFailed,
                          format("empty scan: no valid point (%.0f points, %.0f NaN/inf, %.0f outside %.1f-%.1f m)",
                                 static_cast<double>(counts.input), static_cast<double>(counts.invalid),
                                 static_cast<double>(counts.out_of_range), config_.scan.min_range_m, config_.scan.max_range_m));
  return true;
}

// The window and the map around it: window_sigmas of the prior along x, y (map) and yaw; the coarse search
// runs only when that is wider than the fine stage's capture. The tiles meeting the window widened by the
// scan's reach are the map of this request; none: no_map.
bool Relocalizer::gatherTiles(Attempt& attempt) {
  const Matrix6d& P = attempt.request.prior_covariance;
  attempt.window_half = Eigen::Vector3d(config_.window_sigmas * std::sqrt(P(0, 0)), config_.window_sigmas * std::sqrt(P(1, 1)),
                                        std::min(M_PI, config_.window_sigmas * std::sqrt(P(5, 5))));
  const Eigen::Vector3d& half = attempt.window_half;
  attempt.coarse = std::max(half.x(), half.y()) > config_.capture_m || half.z() > config_.capture_rad;
  attempt.prior_xy_m = attempt.prior.translation().head<2>();
  const Eigen::Vector2d& t0 = attempt.prior_xy_m;
  const Eigen::Vector2d extent = (attempt.coarse ? Eigen::Vector2d(half.head<2>()) : Eigen::Vector2d::Zero().eval()) +
                                 Eigen::Vector2d::Constant(attempt.counts.max_range_m + 1.0);
  tile_list_.clear();
  tiles_.tilesIn(t0 - extent, t0 + extent, tile_list_);
  tile_set_.assign(tile_list_);
  tile_set_.setSearchRadius(config_.search_radius_m);
  attempt.result.tiles = tile_set_.tileCount();
  if (tile_set_.empty())
    return attempt.finish(RelocalizationStatus::kNoMap,
                          format("no map tile within %.0f m of the prior (%.1f, %.1f)", extent.maxCoeff(), t0.x(), t0.y()));
  return true;
}

// The height band: with too few scan points at the map's heights the prior's z (or tilt) is probably wrong,
// and nothing else in the scan has a counterpart in the map.
bool Relocalizer::checkBand(Attempt& attempt) const {
  const ScanSelectionCounts& counts = attempt.counts;
  const auto& geometry = tiles_.geometry();
  if (counts.band < config_.min_band_points)
    return attempt.finish(RelocalizationStatus::kFailed,
                          format("only %.0f of %.0f valid scan points lie in the map's height band %.2f..%.2f m at the prior's z %.2f m",
                                 static_cast<double>(counts.band), static_cast<double>(counts.valid),
                                 geometry.band_min_z_m - config_.scan.band_margin_m, geometry.band_max_z_m + config_.scan.band_margin_m,
                                 attempt.prior.translation().z()));
  return true;
}

// The prior in the ICP's sensor-frame terms: it pulls towards the guess on the axes the coarse search does
// not decide (z, roll, pitch), scaled into the ICP's unweighted equations; after a coarse search x, y and
// yaw are held only weakly at its peak (hold_sigma_*), since the prior's sigma there is what was searched.
void Relocalizer::weighPrior(Attempt& attempt) const {
  const Eigen::Matrix3d R0 = attempt.prior.linear();
  attempt.R_level = levellingOf(R0);
  attempt.prior_yaw_rad = yawOf(R0);
  const Matrix6d A0 = sensorToMap(R0);
  attempt.prior_information = (A0.transpose() * attempt.request.prior_covariance * A0).inverse();
  std::array<double, 6>& pull = attempt.pull;
  const double s2 = config_.residual_sigma_m * config_.residual_sigma_m;
  for (int a = 0; a < 6; ++a) pull[static_cast<std::size_t>(a)] = s2 * attempt.prior_information(a, a);
  if (attempt.coarse) {
    pull[0] = pull[1] = s2 / (config_.hold_sigma_m * config_.hold_sigma_m);
    pull[5] = s2 / (config_.hold_sigma_rad * config_.hold_sigma_rad);
  }
  const std::size_t fine = attempt.counts.fine;
  attempt.valley_per_point =
      static_cast<double>(fine) / static_cast<double>(std::max<std::size_t>(1, std::min(fine, config_.profile_points)));
}

// Coarse search: branch and bound over x, y, yaw within the window. A best peak that overlaps the map too
// little says the scan is not where the map is (no_map), whatever the fine stage would make of it.
bool Relocalizer::searchCoarse(Attempt& attempt) {
  RelocalizationResult& result = attempt.result;
  result.coarse_used = true;
  const auto stage = Clock::now();
  const CoarseWindow window{Eigen::Vector3d(attempt.prior_xy_m.x(), attempt.prior_xy_m.y(), attempt.prior_yaw_rad), attempt.window_half};
  attempt.peak = coarse_.search(selector_.levelXy(), window, tile_set_);
  const CoarsePeak& peak = attempt.peak;
  result.timings.coarse_ms += msSince(stage);
  result.coarse_points = coarse_.stats().points;
  result.coarse_score = peak.score;
  result.coarse_peak = peak.pose;
  if (!peak.found || peak.score < config_.min_overlap)
    return attempt.finish(RelocalizationStatus::kNoMap,
                          format("the scan overlaps the map too little within %.1f m / %.1f deg of the prior (best score %.2f < %.2f)",
                                 window.half_width.head<2>().maxCoeff(), window.half_width.z() / kDeg, peak.score, config_.min_overlap));
  return true;
}

// Without a coarse search the overlap is measured at the prior alone, against the same floor.
bool Relocalizer::scoreAtPrior(Attempt& attempt) const {
  RelocalizationResult& result = attempt.result;
  const auto stage = Clock::now();
  const Eigen::Vector3d prior_pose(attempt.prior_xy_m.x(), attempt.prior_xy_m.y(), attempt.prior_yaw_rad);
  result.coarse_score = CoarseMatcher::scoreAt(selector_.levelXy(), prior_pose, tile_set_);
  result.timings.coarse_ms = msSince(stage);
  if (result.coarse_score < config_.min_overlap)
    return attempt.finish(RelocalizationStatus::kNoMap, format("the scan overlaps the map too little at the prior (score %.2f < %.2f)",
                                                               result.coarse_score, config_.min_overlap));
  return true;
}

// Fine registration from `T_start` (the coarse peak or the prior): the two-pass ICP, then the valley profile
// along its weakest direction, whose minimum is the answer there (the ICP alone hardly moves along a wall).
Relocalizer::FineMatch Relocalizer::registerFine(Attempt& attempt, const Eigen::Isometry3d& T_start) {
  const auto stage = Clock::now();
  FineMatch match = refine(T_start, attempt.pull);
  profileFine(attempt, match);
  attempt.result.timings.fine_ms += msSince(stage);
  return match;
}

// The valley profile of an ICP match: moves it to the profile's minimum and keeps the profile's readings.
void Relocalizer::profileFine(const Attempt& attempt, FineMatch& match) {
  const ValleyProfile& profile = alongValley(match, attempt.pull);
  match.valley.evidence = profile.evidence * attempt.valley_per_point;
  match.valley.second_gap = profile.second_gap * attempt.valley_per_point;
  match.valley.shift_m = profile.best_offset_m;
  match.valley.second_distance_m = profile.second_offset_m - profile.best_offset_m;
}

// Distinct peaks scoring nearly as high as the best, refined the same way: each is the same solution, a
// clearly better one (the coarse peak misled: it replaces the answer) or a second solution that explains the
// scan as well (ambiguous: failed). A coarse score alone cannot tell: along a wall the scores are flat.
bool Relocalizer::checkDistinctPeaks(Attempt& attempt) {
  RelocalizationResult& result = attempt.result;
  const CoarsePeak& peak = attempt.peak;
  std::vector<Eigen::Vector3d> excluded{peak.pose};
  for (std::size_t check = 0; check < config_.max_peak_checks; ++check) {
    const auto stage = Clock::now();
    const CoarsePeak other = coarse_.distinctPeak(excluded, config_.ambiguity_ratio * peak.score, tile_set_);
    result.timings.coarse_ms += msSince(stage);
    if (!other.found) break;
    excluded.push_back(other.pose);
    if (other.score / peak.score > result.second_peak_ratio) {
      result.second_peak_ratio = other.score / peak.score;
      result.second_peak = other.pose;
    }
    if (onProfiledStretch(attempt.best, other.pose)) continue;
    const std::optional<FineMatch> refined = registerAlternative(attempt, attempt.guessAt(other.pose));
    if (!refined) continue;
    const FineMatch& alternative = *refined;
    if (!apart(alternative.T_map_sensor, attempt.best.T_map_sensor, config_.same_solution_m, config_.same_solution_rad)) continue;
    const double cost = alternative.evaluation.cost, best_cost = attempt.best.evaluation.cost;
    if (cost < best_cost + config_.ambiguity_margin && best_cost < cost + config_.ambiguity_margin)
      return refuseSecondSolution(attempt, alternative, other.score / peak.score);
    if (cost < best_cost) attempt.best = alternative;
  }
  return true;
}

// An alternative's fine registration: its ICP first; where that converges onto the stretch the best's valley
// profile covered, it is the same valley (nullopt: no profile of its own), else profiled as the best was.
std::optional<Relocalizer::FineMatch> Relocalizer::registerAlternative(Attempt& attempt, const Eigen::Isometry3d& T_start) {
  const auto stage = Clock::now();
  FineMatch match = refine(T_start, attempt.pull);
  const Eigen::Isometry3d& T = match.T_map_sensor;
  const bool same_valley = !config_.profile_same_valley_peaks && onProfiledStretch(attempt.best, Eigen::Vector3d(T.translation().x(), T.translation().y(), yawOf(T.linear())));
  if (!same_valley) profileFine(attempt, match);
  attempt.result.timings.fine_ms += msSince(stage);
  if (same_valley) return std::nullopt;
  return match;
}

// A peak on the stretch the valley profile of `best` has already covered (along its weakest direction, and
// within one solution across it and in yaw) is that profile's business, not a second solution.
bool Relocalizer::onProfiledStretch(const FineMatch& best, const Eigen::Vector3d& peak_pose) const {
  const Eigen::Isometry3d& T = best.T_map_sensor;
  const Eigen::Vector3d offset = T.inverse() * Eigen::Vector3d(peak_pose.x(), peak_pose.y(), T.translation().z());
  const Eigen::Vector3d weak = weakestDirection(best).head<3>().normalized();
  const double along = offset.dot(weak), across = (offset - along * weak).head<2>().norm();
  const double turn = std::abs(std::remainder(peak_pose.z() - yawOf(T.linear()), 2.0 * M_PI));
  return std::abs(along) <= config_.valley.half_steps * config_.valley.step_m && across <= config_.same_solution_m &&
         turn <= config_.same_solution_rad;
}

bool Relocalizer::refuseSecondSolution(Attempt& attempt, const FineMatch& alternative, double peak_ratio) const {
  const FineMatch& best = attempt.best;
  const Eigen::Vector3d d = (alternative.T_map_sensor.translation() - best.T_map_sensor.translation());
  const double turn_rad = std::abs(std::remainder(yawOf(alternative.T_map_sensor.linear()) - yawOf(best.T_map_sensor.linear()), 2 * M_PI));
  attempt.result.T_map_sensor = best.T_map_sensor;
  return attempt.finish(RelocalizationStatus::kFailed,
                        format("ambiguous: a second solution %.1f m / %.1f deg away explains the scan as well (cost %.1f vs %.1f; "
                               "coarse scores %.2f of the best)",
                               d.head<2>().norm(), turn_rad / kDeg, alternative.evaluation.cost, best.evaluation.cost, peak_ratio));
}

// The answer's figures: pose, fit, valley readings and covariance: the inliers' information at their
// residual scale, restricted to the directions the scan constrains, plus the prior's.
void Relocalizer::reportMatch(Attempt& attempt) const {
  RelocalizationResult& result = attempt.result;
  const FineMatch& best = attempt.best;
  result.evidence = best.valley.evidence;
  result.valley_second_gap = best.valley.second_gap;
  result.profile_shift_m = best.valley.shift_m;
  if (attempt.coarse) {
    result.coarse_yaw_steps = coarse_.stats().yaw_steps;
    result.coarse_nodes = coarse_.stats().nodes_scored;
  }
  const Evaluation& e = best.evaluation;
  result.icp_iterations = best.iterations;
  result.T_map_sensor = best.T_map_sensor;
  result.fitness_m = e.fitness_m;
  result.cost = e.cost;
  result.inliers = e.inliers;
  result.inlier_ratio = attempt.counts.fine ? static_cast<double>(e.inliers) / static_cast<double>(attempt.counts.fine) : 0.0;
  result.degenerate = e.degeneracy.axis_degenerate;
  const double sigma = std::max(e.fitness_m, 0.01);
  const Matrix6d& keep = e.degeneracy.projection;
  const Matrix6d information = keep.transpose() * e.information * keep / (sigma * sigma) + attempt.prior_information;
  const Matrix6d A = sensorToMap(best.T_map_sensor.linear());
  result.covariance = A * information.inverse() * A.transpose();
  result.covariance = 0.5 * (result.covariance + result.covariance.transpose());
}

// Verdict: the checks on the answer in the order of docs/relocalization.md (the first failing one decides),
// then ok.
bool Relocalizer::judgeMatch(Attempt& attempt) const {
  if (!checkStability(attempt) || !checkFit(attempt) || !checkValley(attempt) || !checkPosteriorSigma(attempt)) return false;
  const RelocalizationResult& result = attempt.result;
  return attempt.finish(RelocalizationStatus::kOk,
                        format("matched: score %.2f, second peak %.2f, inlier ratio %.2f, fitness %.3f m, evidence %.1f", result.coarse_score,
                               result.second_peak_ratio, result.inlier_ratio, result.fitness_m, result.evidence));
}

// The fine stage may move far along the weakest direction (a coarse peak on a revetment is placed badly
// along it; the valley profile is there to find the minimum), not across it: that is an unstable match.
bool Relocalizer::checkStability(Attempt& attempt) const {
  const Eigen::Isometry3d& T = attempt.best.T_map_sensor;
  const Eigen::Isometry3d& guess = attempt.best.T_start;
  const Eigen::Vector3d moved = guess.inverse() * T.translation();
  const Eigen::Vector3d weak = weakestDirection(attempt.best).head<3>().normalized();
  const double along = std::abs(moved.dot(weak)), across = (moved - moved.dot(weak) * weak).head<2>().norm();
  const double turn = std::abs(std::remainder(yawOf(T.linear()) - yawOf(guess.linear()), 2.0 * M_PI));
  if (across > config_.max_fine_shift_m || along > config_.max_fine_slide_m || turn > config_.max_fine_turn_rad)
    return attempt.finish(RelocalizationStatus::kFailed,
                          format("unstable: the fine stage moved %.2f m across and %.2f m along the weakest direction and %.2f deg from "
                                 "its start (limits %.2f m, %.2f m)",
                                 across, along, turn / kDeg, config_.max_fine_shift_m, config_.max_fine_slide_m));
  return true;
}

// Too few inliers or too large residuals at the answer: the scan matched a place that only resembles it.
bool Relocalizer::checkFit(Attempt& attempt) const {
  const RelocalizationResult& result = attempt.result;
  if (result.inlier_ratio < config_.min_inlier_ratio || result.fitness_m > config_.max_fitness_m)
    return attempt.finish(RelocalizationStatus::kFailed,
                          format("poor match: inlier ratio %.2f (min %.2f), fitness %.3f m (max %.3f) within %.2f m", result.inlier_ratio,
                                 config_.min_inlier_ratio, result.fitness_m, config_.max_fitness_m, config_.inlier_distance_m));
  return true;
}

// The valley along the weakest direction: too flat, the direction is undetermined (degenerate); a second
// minimum nearly as low, it is ambiguous (failed). Flatness is checked first: in a flat valley a "second
// minimum" is noise, and the answer is still right across it.
bool Relocalizer::checkValley(Attempt& attempt) const {
  RelocalizationResult& result = attempt.result;
  const Eigen::Vector3d weak = attempt.best.T_map_sensor.linear() * weakestDirection(attempt.best).head<3>();
  if (result.evidence < config_.min_evidence) {
    // The valley is flat along `weak` although the normal equations may still look confident there: the
    // answer must carry no information along it, or a boat would take the along-bank position for a
    // measurement.
    result.covariance.topLeftCorner<3, 3>() +=
        config_.undetermined_sigma_m * config_.undetermined_sigma_m * weak.normalized() * weak.normalized().transpose();
    return attempt.finish(RelocalizationStatus::kDegenerate,
                          format("degenerate: along (%.2f, %.2f) of the map the cost rises by only %.1f points' worth within %.2f m "
                                 "(min %.1f): the scan does not fix that direction",
                                 weak.x(), weak.y(), result.evidence, config_.valley.evidence_offset_m, config_.min_evidence));
  }
  if (result.valley_second_gap < config_.ambiguity_margin)
    return attempt.finish(RelocalizationStatus::kFailed,
                          format("ambiguous: along (%.2f, %.2f) of the map a second minimum %.2f m from the answer costs only %.1f points' worth "
                                 "more (min %.1f)",
                                 weak.x(), weak.y(), std::abs(attempt.best.valley.second_distance_m), result.valley_second_gap,
                                 config_.ambiguity_margin));
  return true;
}

// A posterior sigma beyond max_sigma: an axis neither the scan nor the prior pins (degenerate).
bool Relocalizer::checkPosteriorSigma(Attempt& attempt) const {
  const RelocalizationResult& result = attempt.result;
  std::string wide;
  for (int a = 0; a < 6; ++a) {
    const double s = std::sqrt(result.covariance(a, a)), limit = config_.max_sigma[static_cast<std::size_t>(a)];
    if (s > limit)
      wide += std::string(wide.empty() ? "" : ", ") + kAxisNames[a] +
              (a < 3 ? format(" %.3f m (max %.3f)", s, limit) : format(" %.2f deg (max %.2f)", s / kDeg, limit / kDeg));
  }
  if (wide.empty()) return true;
  std::string axes;
  for (int a = 0; a < 6; ++a)
    if (result.degenerate[static_cast<std::size_t>(a)]) axes += std::string(axes.empty() ? "" : " ") + kAxisNames[a];
  return attempt.finish(RelocalizationStatus::kDegenerate, "degenerate: posterior sigma " + wide + "; the scan cannot see sensor axes " +
                                                               (axes.empty() ? std::string("(none)") : axes));
}

}  // namespace rivermap::relocalization
