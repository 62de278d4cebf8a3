#pragma once
// The coarse stage: branch and bound over x, y and yaw of the height-band scan against the tiles' likelihood
// pyramids (in the spirit of correlative scan matching and Cartographer's fast correlative matcher, our
// own implementation). For each yaw of the window (step: `yaw_step_cells` cells at the farthest point) the
// scan's cells are computed once; depth-first search descends from windows of 2^H cells to single cells,
// visiting children best first and pruning every node whose bound (the level's max-grid score) is not above
// the best leaf so far. distinctPeak() searches again with neighbourhoods of earlier peaks excluded: the
// relocalizer refines such peaks to tell a second solution (ambiguous) from the same one.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "server/relocalization/tile_set.hpp"

namespace rivermap::relocalization {

struct CoarseConfig {
  double max_range_m = 80.0;       ///< farther points are left out (they set the angular step)
  std::size_t max_points = 600;    ///< 2D points after one-per-cell decimation (uniform subsample beyond)
  double yaw_step_cells = 2.0;     ///< the yaw step moves the farthest point by this many cells
  double min_score = 0.10;         ///< mean likelihood (0..1) below which no leaf is a candidate
  /// Distinct peaks: leaves farther than this from an excluded peak (in x/y, or in yaw) are "elsewhere".
  double distinct_distance_m = 1.0;
  double distinct_angle_rad = 0.035;  ///< 2 deg
};

/// Search window: centre and half widths, map frame (x, y [m], yaw [rad]).
struct CoarseWindow {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_width = Eigen::Vector3d::Zero();
};

struct CoarsePeak {
  bool found = false;                              ///< a leaf above the floor
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  ///< x, y, yaw of the leaf
  double score = 0.0;                              ///< its mean likelihood 0..1
};

struct CoarseStats {
  std::size_t points = 0, yaw_steps = 0, nodes_scored = 0;
  double angular_step_rad = 0.0;
};

class CoarseMatcher {
 public:
  explicit CoarseMatcher(const CoarseConfig& config) : config_(config) {}

  /// The best leaf of the window. `points_level`: scan points of the band in the levelled sensor frame (the
  /// prior's roll and pitch removed, yaw not), x/y only; a candidate maps p to Rz(yaw) p + (x, y).
  CoarsePeak search(const std::vector<Eigen::Vector2d>& points_level, const CoarseWindow& window, const TileSet& map);
  /// After search(): the best leaf scoring above `floor` (0..1) outside the neighbourhoods of `excluded` poses.
  CoarsePeak distinctPeak(const std::vector<Eigen::Vector3d>& excluded, double floor, const TileSet& map);
  const CoarseStats& stats() const { return stats_; }

  /// Mean likelihood (0..1) of the points at one pose: the overlap of the scan with the map there.
  static double scoreAt(const std::vector<Eigen::Vector2d>& points_level, const Eigen::Vector3d& pose, const TileSet& map);

  const CoarseConfig& config() const { return config_; }

 private:
  struct Node {
    std::int32_t yaw = 0, ox = 0, oy = 0, level = 0;
    std::int64_t score = 0;
  };
  struct Exclusion {  ///< in search units: yaw steps and offset cells
    double yaw = 0, x = 0, y = 0;
  };
  void decimate(const std::vector<Eigen::Vector2d>& points, double resolution_m);
  void prepareYaws(const CoarseWindow& window, double resolution_m);
  Node runSearch(const TileSet& map, std::int64_t min_score);
  void descend(const TileSet& map, const Node& node, Node& best);
  bool excluded(const Node& node) const;
  CoarsePeak peakOf(const Node& node) const;

  CoarseConfig config_;
  CoarseStats stats_;
  std::vector<Exclusion> exclusions_;
  double exclusion_cells_ = 0, exclusion_yaw_steps_ = 0;
  // Reused across searches.
  std::vector<Eigen::Vector2d> points_;
  std::vector<std::int64_t> cell_keys_;
  std::vector<std::size_t> order_;
  std::vector<Eigen::Vector2d> kept_;
  std::vector<std::vector<GridCell>> yaw_cells_;  ///< per yaw step: the points' cells at offset (0, 0)
  std::vector<double> yaws_;
  std::vector<std::vector<Node>> children_;       ///< per level: the children being visited
  std::vector<Node> roots_;
  std::int32_t offsets_x_ = 0, offsets_y_ = 0;    ///< candidate offsets per axis
  int top_level_ = 0;
  double resolution_m_ = 0.0, origin_x_m_ = 0.0, origin_y_m_ = 0.0;
};

}  // namespace rivermap::relocalization
