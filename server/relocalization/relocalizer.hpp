#pragma once
// Relocalization of one downsampled scan against the base map (docs/relocalization.md), in stages that hand
// each other one Attempt (relocalizer.cpp):
//  1. checks and band (checkRequest, gatherTiles, checkBand): a rigid prior and a valid covariance; scan
//     selection: valid points within range whose map height at the prior lies in the map's band; the tiles
//     around the window; too few band points: failed;
//  2. coarse search (searchCoarse) when the prior is poorer than the fine stage's capture range: branch and
//     bound over x, y, yaw within window_sigmas of the prior (else scoreAtPrior); no_map when the best peak
//     overlaps the map too little;
//  3. fine registration (registerFine): LMedS point-to-plane ICP over the tiles' point indices, from the best
//     peak, with the prior's pull (weighPrior);
//  4. the weakest direction of x, y, yaw (along a revetment): the robust cost is profiled along it with the
//     other axes re-optimized (ValleyProfiler); its minimum is the answer along that direction, which the
//     ICP alone reaches only from a few cm; a profile that hardly rises beside its minimum means the
//     direction is not determined (degenerate), a second minimum nearly as low that it is ambiguous;
//  5. ambiguity (checkDistinctPeaks): distinct peaks scoring nearly as high are refined too (their ICP, and
//     their own valley profile unless the ICP ends on the stretch the answer's profile covered); one that ends
//     elsewhere with nearly as low a cost makes the match ambiguous (failed), one that ends at the same pose
//     is the same peak;
//  6. verdict (reportMatch, judgeMatch): inliers, fitness, information, degeneracy, covariance at the matched
//     pose (directions the scan cannot see carry only the prior's information); an unstable or poor match is
//     failed, a flat valley or a posterior sigma beyond max_sigma degenerate.
// One Relocalizer per thread (it reuses buffers); the tiles it reads are shared and immutable. It is one
// RelocalizationMethod: another plugs in beside it through that interface.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "server/relocalization/coarse_matcher.hpp"
#include "server/relocalization/match_cost.hpp"
#include "server/relocalization/relocalization_method.hpp"
#include "server/relocalization/relocalization_types.hpp"
#include "server/relocalization/scan_selection.hpp"
#include "server/relocalization/tile_set.hpp"
#include "server/relocalization/tile_source.hpp"
#include "server/relocalization/valley_profile.hpp"
#include "shared/registration/lmeds_icp.hpp"

namespace rivermap::relocalization {

registration::IcpConfig defaultRelocalizationIcp();

struct RelocalizerConfig {
  ScanSelectionConfig scan;
  double search_radius_m = 1e9;       ///< nearest-point search radius (the LMedS scale wants the far pairs too)
  std::size_t min_band_points = 50;   ///< fewer in the band: failed (the prior's height is probably wrong)

  // When and where to search.
  double window_sigmas = 3.0;    ///< the coarse window is this many prior sigmas each way
  double capture_m = 0.3;        ///< the fine stage alone converges from within this (window half width)...
  double capture_rad = 0.026;    ///< ...and this (1.5 deg); a wider window runs the coarse search
  CoarseConfig coarse;
  /// The ICP runs twice: first with its robust scale held at least wide_min_scale_m (features a coarse cell
  /// away still pull; walls alone would leave the along-bank direction where the coarse peak put it), then
  /// with icp's own settings. No solution remapping: weak directions are held by the pull below instead, and
  /// judged afterwards from the information.
  registration::IcpConfig icp = defaultRelocalizationIcp();
  double wide_min_scale_m = 0.15;
  int wide_iterations = 5;
  double residual_sigma_m = 0.03;  ///< scales the prior's information into the ICP's (unweighted) equations
  double hold_sigma_m = 0.5;       ///< after a coarse search: a weak pull of x, y towards its peak...
  double hold_sigma_rad = 0.035;   ///< ...and of yaw (2 deg)

  /// The valley profile along the weakest direction, on at most profile_points of the fine points. Its rise
  /// within valley.evidence_offset_m of the minimum must reach min_evidence points' worth (tau^2 units over
  /// the whole fine set), or the direction counts as undetermined.
  ValleyConfig valley;
  std::size_t profile_points = 1000;
  double min_evidence = 10.0;
  /// An answer refused for too little evidence along the weakest direction reports this sigma along it [m].
  double undetermined_sigma_m = 5.0;

  // Acceptance.
  double min_overlap = 0.20;            ///< coarse score (mean likelihood) below this: no_map
  double ambiguity_ratio = 0.90;        ///< distinct peaks scoring at least this fraction of the best are refined
  std::size_t max_peak_checks = 3;      ///< at most this many of them
  /// A refined peak whose ICP ends on the stretch the answer's profile covered is that valley and gets no
  /// profile of its own; true: it is profiled anyway (as before 2026-12-22, for benchmarks' baselines).
  bool profile_same_valley_peaks = false;
  double ambiguity_margin = 8.0;        ///< a solution elsewhere costing less than best + this (tau^2 units): ambiguous
  double same_solution_m = 0.3;         ///< refined peaks closer than this (and same_solution_rad) are one solution
  double same_solution_rad = 0.0175;    ///< 1 deg
  double inlier_distance_m = 0.10;      ///< inlier: residual within this at the matched pose
  double min_inlier_ratio = 0.70;       ///< demo: true matches 0.89..1.0, scans matched at a wrong place (kidnapped priors) <= 0.52
  double max_fitness_m = 0.07;
  double max_fine_shift_m = 0.75;       ///< the fine stage moving farther from its start across the weakest direction...
  double max_fine_slide_m = 1.5;        ///< ...or farther than this along it: failed (unstable)
  double max_fine_turn_rad = 0.05;      ///< ~3 deg
  /// Posterior sigma (x, y, z [m], roll, pitch, yaw [rad], map axes) beyond which the result is degenerate:
  /// what the scan cannot see keeps the prior's sigma, so a tight prior (z from the water level) passes.
  std::array<double, 6> max_sigma{0.05, 0.05, 0.10, 0.0087, 0.0087, 0.0035};
};

class Relocalizer final : public RelocalizationMethod {
 public:
  Relocalizer(TileSource& tiles, const RelocalizerConfig& config);

  const char* name() const override { return "rivermap"; }
  /// Never throws for bad scans or priors (they come back failed with a reason); a corrupt tile's InputError
  /// from the tile source propagates.
  RelocalizationResult relocalize(const RelocalizationRequest& request) override;

  const RelocalizerConfig& config() const { return config_; }
  /// The points of the last request (valid, band, fine), e.g. to run another method on the same ones.
  const ScanSelector& selection() const { return selector_; }

 private:
  struct Evaluation;
  struct FineMatch;
  struct Attempt;

  // The stages of relocalize(), in order (docs/relocalization.md, "Method"). Those that can decide the status
  // (Attempt::finish) return false when they did, and the later stages do not run.
  bool checkRequest(Attempt& attempt);
  bool gatherTiles(Attempt& attempt);
  bool checkBand(Attempt& attempt) const;
  void weighPrior(Attempt& attempt) const;
  bool searchCoarse(Attempt& attempt);
  bool scoreAtPrior(Attempt& attempt) const;
  FineMatch registerFine(Attempt& attempt, const Eigen::Isometry3d& T_start);
  std::optional<FineMatch> registerAlternative(Attempt& attempt, const Eigen::Isometry3d& T_start);
  void profileFine(const Attempt& attempt, FineMatch& match);
  bool checkDistinctPeaks(Attempt& attempt);
  void reportMatch(Attempt& attempt) const;
  bool judgeMatch(Attempt& attempt) const;

  // Parts of the stages.
  Evaluation evaluate(const Eigen::Isometry3d& T_map_sensor) const;
  /// ICP from `guess`: the wide stage (when `wide`), then `iterations` of the tight one (0: icp's own).
  FineMatch refine(const Eigen::Isometry3d& guess, const std::array<double, 6>& prior_information, bool wide = true, int iterations = 0);
  Eigen::Matrix<double, 6, 1> weakestDirection(const FineMatch& match) const;
  /// Moves `match` to the valley profile's minimum; returns the profile.
  const ValleyProfile& alongValley(FineMatch& match, const std::array<double, 6>& pull);
  bool onProfiledStretch(const FineMatch& best, const Eigen::Vector3d& peak_pose) const;
  bool refuseSecondSolution(Attempt& attempt, const FineMatch& alternative, double peak_ratio) const;
  bool checkStability(Attempt& attempt) const;
  bool checkFit(Attempt& attempt) const;
  bool checkValley(Attempt& attempt) const;
  bool checkPosteriorSigma(Attempt& attempt) const;

  TileSource& tiles_;
  RelocalizerConfig config_;
  ScanSelector selector_;
  ValleyProfiler valley_;
  CoarseMatcher coarse_;
  registration::LmedsIcp icp_;
  TileSet tile_set_;
  // Reused across requests.
  std::vector<std::shared_ptr<const map_store::MapTile>> tile_list_;
  std::vector<Eigen::Vector3d> profile_points_;
};

}  // namespace rivermap::relocalization
