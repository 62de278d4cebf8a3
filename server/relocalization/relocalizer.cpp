#include "server/relocalization/relocalizer.hpp"

#include <algorithm>
#include <chrono>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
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

struct Relocalizer::Refined {
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
  Evaluation evaluation;
  int iterations = 0;
};

Relocalizer::Refined Relocalizer::refine(const Eigen::Isometry3d& guess, const std::array<double, 6>& prior_information, bool wide,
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
  return {matched.T_map_sensor, evaluate(matched.T_map_sensor), done + matched.iterations};
}

// The weakest direction of x, y and yaw (yaw scaled to metres as the degeneracy analysis does) in the
// information of the match, as a sensor-frame tangent (translation part of unit length or less).
Eigen::Matrix<double, 6, 1> Relocalizer::weakestDirection(const Refined& refined) const {
  const Matrix6d& H = refined.evaluation.information;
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

const ValleyProfile& Relocalizer::alongValley(Refined& refined, const std::array<double, 6>& pull) {
  const auto& fine = selector_.fine();
  profile_points_.clear();
  const std::size_t stride = std::max<std::size_t>(1, (fine.size() + config_.profile_points - 1) / std::max<std::size_t>(1, config_.profile_points));
  for (std::size_t i = 0; i < fine.size(); i += stride) profile_points_.push_back(fine[i]);
  const ValleyProfile& profile = valley_.profile(profile_points_, tile_set_, refined.T_map_sensor, weakestDirection(refined), pull);
  refined.T_map_sensor = profile.T_best;
  refined.evaluation = evaluate(profile.T_best);
  return profile;
}

RelocalizationResult Relocalizer::relocalize(const RelocalizationRequest& request) {
  const auto start = Clock::now();
  RelocalizationResult result;
  result.stamp_s = request.stamp_s;
  result.input_points = request.scan_sensor.size();
  result.T_map_sensor = request.T_map_sensor_prior;
  result.covariance = request.prior_covariance;
  const auto finish = [&](RelocalizationStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.timings.total_ms = msSince(start);
    return result;
  };

  const Eigen::Isometry3d& prior = request.T_map_sensor_prior;
  if (!prior.matrix().allFinite() || !prior.linear().isUnitary(1e-6))
    return finish(RelocalizationStatus::kFailed, "invalid prior: T_map_sensor is not a finite rigid transform");
  if (!validCovariance(request.prior_covariance))
    return finish(RelocalizationStatus::kFailed, "invalid prior covariance: not finite, symmetric with a positive diagonal");
  const auto& geometry = tiles_.geometry();
  const ScanSelectionCounts counts = selector_.select(request.scan_sensor, prior, geometry.band_min_z_m, geometry.band_max_z_m);
  result.invalid_points = counts.invalid;
  result.band_points = counts.band;
  result.fine_points = counts.fine;
  if (counts.valid == 0)
    return finish(RelocalizationStatus::kFailed,
                  format("empty scan: no valid point (%.0f points, %.0f NaN/inf, %.0f outside %.1f-%.1f m)",
                         static_cast<double>(counts.input), static_cast<double>(counts.invalid),
                         static_cast<double>(counts.out_of_range), config_.scan.min_range_m, config_.scan.max_range_m));

  // The window: window_sigmas of the prior along x, y (map) and yaw; coarse only beyond the capture range.
  const Matrix6d& P = request.prior_covariance;
  const Eigen::Vector3d half(config_.window_sigmas * std::sqrt(P(0, 0)), config_.window_sigmas * std::sqrt(P(1, 1)),
                             std::min(M_PI, config_.window_sigmas * std::sqrt(P(5, 5))));
  const bool coarse = std::max(half.x(), half.y()) > config_.capture_m || half.z() > config_.capture_rad;
  const Eigen::Vector2d t0 = prior.translation().head<2>();
  const Eigen::Vector2d extent =
      (coarse ? Eigen::Vector2d(half.head<2>()) : Eigen::Vector2d::Zero().eval()) + Eigen::Vector2d::Constant(counts.max_range_m + 1.0);
  tile_list_.clear();
  tiles_.tilesIn(t0 - extent, t0 + extent, tile_list_);
  tile_set_.assign(tile_list_);
  tile_set_.setSearchRadius(config_.search_radius_m);
  result.tiles = tile_set_.tileCount();
  if (tile_set_.empty())
    return finish(RelocalizationStatus::kNoMap, format("no map tile within %.0f m of the prior (%.1f, %.1f)", extent.maxCoeff(), t0.x(), t0.y()));
  if (counts.band < config_.min_band_points)
    return finish(RelocalizationStatus::kFailed,
                  format("only %.0f of %.0f valid scan points lie in the map's height band %.2f..%.2f m at the prior's z %.2f m",
                         static_cast<double>(counts.band), static_cast<double>(counts.valid),
                         geometry.band_min_z_m - config_.scan.band_margin_m, geometry.band_max_z_m + config_.scan.band_margin_m,
                         prior.translation().z()));
  const Eigen::Matrix3d R0 = prior.linear(), R_level = levellingOf(R0);
  const double yaw0 = yawOf(R0);
  const auto& level_xy = selector_.levelXy();

  // The prior in the ICP's sensor-frame terms; it pulls towards the guess on the axes the coarse search did
  // not decide (z, roll, pitch), scaled into the ICP's unweighted equations.
  const Matrix6d A0 = sensorToMap(R0);
  const Matrix6d prior_information = (A0.transpose() * P * A0).inverse();
  std::array<double, 6> pull{};
  const double s2 = config_.residual_sigma_m * config_.residual_sigma_m;
  for (int a = 0; a < 6; ++a) pull[static_cast<std::size_t>(a)] = s2 * prior_information(a, a);
  if (coarse) {
    pull[0] = pull[1] = s2 / (config_.hold_sigma_m * config_.hold_sigma_m);
    pull[5] = s2 / (config_.hold_sigma_rad * config_.hold_sigma_rad);
  }
  const auto guessAt = [&](const Eigen::Vector3d& peak) {
    Eigen::Isometry3d guess = prior;
    guess.linear() = Eigen::AngleAxisd(peak.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_level;
    guess.translation() = Eigen::Vector3d(peak.x(), peak.y(), prior.translation().z());
    return guess;
  };
  const auto apart = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double limit_m, double limit_rad) {
    const double turn = std::abs(std::remainder(yawOf(a.linear()) - yawOf(b.linear()), 2.0 * M_PI));
    return (a.translation().head<2>() - b.translation().head<2>()).norm() > limit_m || turn > limit_rad;
  };

  Refined best;
  Eigen::Isometry3d guess = prior;
  double fine_ms = 0.0;
  // The valley profile of a refined answer, scaled from its subset of points to the whole fine set.
  const double per_point = static_cast<double>(counts.fine) / static_cast<double>(std::max<std::size_t>(1, std::min(counts.fine, config_.profile_points)));
  const auto alongWeakest = [&](Refined& refined) {
    const ValleyProfile& profile = alongValley(refined, pull);
    return std::array<double, 4>{profile.evidence * per_point, profile.second_gap * per_point, profile.best_offset_m,
                                 profile.second_offset_m - profile.best_offset_m};
  };
  std::array<double, 4> valley{};

  if (coarse) {
    result.coarse_used = true;
    auto stage = Clock::now();
    const CoarsePeak peak = coarse_.search(level_xy, CoarseWindow{Eigen::Vector3d(t0.x(), t0.y(), yaw0), half}, tile_set_);
    result.timings.coarse_ms += msSince(stage);
    result.coarse_points = coarse_.stats().points;
    result.coarse_score = peak.score;
    result.coarse_peak = peak.pose;
    if (!peak.found || peak.score < config_.min_overlap)
      return finish(RelocalizationStatus::kNoMap,
                    format("the scan overlaps the map too little within %.1f m / %.1f deg of the prior (best score %.2f < %.2f)",
                           half.head<2>().maxCoeff(), half.z() / kDeg, peak.score, config_.min_overlap));
    stage = Clock::now();
    guess = guessAt(peak.pose);
    best = refine(guess, pull);
    valley = alongWeakest(best);
    fine_ms += msSince(stage);
    // Distinct peaks nearly as high: refined, they are either the same solution or a second one.
    std::vector<Eigen::Vector3d> excluded{peak.pose};
    for (std::size_t check = 0; check < config_.max_peak_checks; ++check) {
      stage = Clock::now();
      const CoarsePeak other = coarse_.distinctPeak(excluded, config_.ambiguity_ratio * peak.score, tile_set_);
      result.timings.coarse_ms += msSince(stage);
      if (!other.found) break;
      excluded.push_back(other.pose);
      if (other.score / peak.score > result.second_peak_ratio) {
        result.second_peak_ratio = other.score / peak.score;
        result.second_peak = other.pose;
      }
      // A peak on the stretch the valley profile has already covered is that profile's business.
      const Eigen::Vector3d offset = best.T_map_sensor.inverse() * Eigen::Vector3d(other.pose.x(), other.pose.y(), best.T_map_sensor.translation().z());
      const Eigen::Vector3d weak = weakestDirection(best).head<3>().normalized();
      const double along = offset.dot(weak), across = (offset - along * weak).head<2>().norm();
      const double turn = std::abs(std::remainder(other.pose.z() - yawOf(best.T_map_sensor.linear()), 2.0 * M_PI));
      if (std::abs(along) <= config_.valley.half_steps * config_.valley.step_m && across <= config_.same_solution_m &&
          turn <= config_.same_solution_rad)
        continue;
      stage = Clock::now();
      const Eigen::Isometry3d other_guess = guessAt(other.pose);
      Refined alternative = refine(other_guess, pull);
      const std::array<double, 4> alternative_valley = alongWeakest(alternative);
      fine_ms += msSince(stage);
      if (!apart(alternative.T_map_sensor, best.T_map_sensor, config_.same_solution_m, config_.same_solution_rad)) continue;
      const double a = alternative.evaluation.cost, b = best.evaluation.cost;
      if (a < b + config_.ambiguity_margin && b < a + config_.ambiguity_margin) {
        const Eigen::Vector3d d = (alternative.T_map_sensor.translation() - best.T_map_sensor.translation());
        result.timings.fine_ms = fine_ms;
        result.T_map_sensor = best.T_map_sensor;
        return finish(RelocalizationStatus::kFailed,
                      format("ambiguous: a second solution %.1f m / %.1f deg away explains the scan as well (cost %.1f vs %.1f; "
                             "coarse scores %.2f of the best)",
                             d.head<2>().norm(),
                             std::abs(std::remainder(yawOf(alternative.T_map_sensor.linear()) - yawOf(best.T_map_sensor.linear()), 2 * M_PI)) / kDeg,
                             a, b, other.score / peak.score));
      }
      if (a < b) best = alternative, guess = other_guess, valley = alternative_valley;  // clearly better: the coarse peak misled
    }
  } else {
    auto stage = Clock::now();
    result.coarse_score = CoarseMatcher::scoreAt(level_xy, Eigen::Vector3d(t0.x(), t0.y(), yaw0), tile_set_);
    result.timings.coarse_ms = msSince(stage);
    if (result.coarse_score < config_.min_overlap)
      return finish(RelocalizationStatus::kNoMap, format("the scan overlaps the map too little at the prior (score %.2f < %.2f)",
                                                         result.coarse_score, config_.min_overlap));
    stage = Clock::now();
    best = refine(prior, pull);
    valley = alongWeakest(best);
    fine_ms += msSince(stage);
  }
  result.evidence = valley[0];
  result.valley_second_gap = valley[1];
  result.profile_shift_m = valley[2];

  if (coarse) {
    result.coarse_yaw_steps = coarse_.stats().yaw_steps;
    result.coarse_nodes = coarse_.stats().nodes_scored;
  }
  const Evaluation& e = best.evaluation;
  const Eigen::Isometry3d& T = best.T_map_sensor;
  result.timings.fine_ms = fine_ms;
  result.icp_iterations = best.iterations;
  result.T_map_sensor = T;
  result.fitness_m = e.fitness_m;
  result.cost = e.cost;
  result.inliers = e.inliers;
  result.inlier_ratio = counts.fine ? static_cast<double>(e.inliers) / static_cast<double>(counts.fine) : 0.0;
  result.degenerate = e.degeneracy.axis_degenerate;
  // Covariance: the inliers' information at their residual scale, restricted to the directions the scan
  // constrains, plus the prior's.
  const double sigma = std::max(e.fitness_m, 0.01);
  const Matrix6d& keep = e.degeneracy.projection;
  const Matrix6d information = keep.transpose() * e.information * keep / (sigma * sigma) + prior_information;
  const Matrix6d A = sensorToMap(T.linear());
  result.covariance = A * information.inverse() * A.transpose();
  result.covariance = 0.5 * (result.covariance + result.covariance.transpose());

  // The fine stage may move far along the weakest direction (a coarse peak on a revetment is placed badly
  // along it; the valley profile is there to find the minimum), not across it.
  {
    const Eigen::Vector3d moved = guess.inverse() * T.translation();
    const Eigen::Vector3d weak = weakestDirection(best).head<3>().normalized();
    const double along = std::abs(moved.dot(weak)), across = (moved - moved.dot(weak) * weak).head<2>().norm();
    const double turn = std::abs(std::remainder(yawOf(T.linear()) - yawOf(guess.linear()), 2.0 * M_PI));
    if (across > config_.max_fine_shift_m || along > config_.max_fine_slide_m || turn > config_.max_fine_turn_rad)
      return finish(RelocalizationStatus::kFailed,
                    format("unstable: the fine stage moved %.2f m across and %.2f m along the weakest direction and %.2f deg from "
                           "its start (limits %.2f m, %.2f m)",
                           across, along, turn / kDeg, config_.max_fine_shift_m, config_.max_fine_slide_m));
  }
  if (result.inlier_ratio < config_.min_inlier_ratio || e.fitness_m > config_.max_fitness_m)
    return finish(RelocalizationStatus::kFailed,
                  format("poor match: inlier ratio %.2f (min %.2f), fitness %.3f m (max %.3f) within %.2f m", result.inlier_ratio,
                         config_.min_inlier_ratio, e.fitness_m, config_.max_fitness_m, config_.inlier_distance_m));
  const Eigen::Vector3d weak = T.linear() * weakestDirection(best).head<3>();
  if (result.evidence < config_.min_evidence) {
    // Checked before ambiguity: in a flat valley a "second minimum" is noise, and the answer is still right
    // across it. The valley is flat along `weak` although the normal equations may still look confident
    // there: the answer must carry no information along it, or a boat would take the along-bank position
    // for a measurement.
    result.covariance.topLeftCorner<3, 3>() += config_.undetermined_sigma_m * config_.undetermined_sigma_m * weak.normalized() * weak.normalized().transpose();
    return finish(RelocalizationStatus::kDegenerate,
                  format("degenerate: along (%.2f, %.2f) of the map the cost rises by only %.1f points' worth within %.2f m "
                         "(min %.1f): the scan does not fix that direction",
                         weak.x(), weak.y(), result.evidence, config_.valley.evidence_offset_m, config_.min_evidence));
  }
  if (result.valley_second_gap < config_.ambiguity_margin)
    return finish(RelocalizationStatus::kFailed,
                  format("ambiguous: along (%.2f, %.2f) of the map a second minimum %.2f m from the answer costs only %.1f points' worth "
                         "more (min %.1f)",
                         weak.x(), weak.y(), std::abs(valley[3]), result.valley_second_gap, config_.ambiguity_margin));
  std::string wide;
  for (int a = 0; a < 6; ++a) {
    const double s = std::sqrt(result.covariance(a, a)), limit = config_.max_sigma[static_cast<std::size_t>(a)];
    if (s > limit)
      wide += std::string(wide.empty() ? "" : ", ") + kAxisNames[a] +
              (a < 3 ? format(" %.3f m (max %.3f)", s, limit) : format(" %.2f deg (max %.2f)", s / kDeg, limit / kDeg));
  }
  if (!wide.empty()) {
    std::string axes;
    for (int a = 0; a < 6; ++a)
      if (result.degenerate[static_cast<std::size_t>(a)]) axes += std::string(axes.empty() ? "" : " ") + kAxisNames[a];
    return finish(RelocalizationStatus::kDegenerate, "degenerate: posterior sigma " + wide + "; the scan cannot see sensor axes " +
                                                         (axes.empty() ? std::string("(none)") : axes));
  }
  return finish(RelocalizationStatus::kOk, format("matched: score %.2f, second peak %.2f, inlier ratio %.2f, fitness %.3f m, evidence %.1f",
                                                  result.coarse_score, result.second_peak_ratio, result.inlier_ratio, e.fitness_m,
                                                  result.evidence));
}

}  // namespace rivermap::relocalization
