#include "shared/registration/translation_search.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::registration {

namespace {

// Mean truncated squared distance of the subsample at T, plus a tie-break towards the guess (a millimetre
// squared per metre of offset: far below any real difference in fit).
double scoreAt(const std::vector<Eigen::Vector3d>& points, const PointMap& map, const Eigen::Isometry3d& T,
               const Eigen::Vector2d& offset, double truncation_m) {
  const double cap = truncation_m * truncation_m;
  double sum = 0.0;
  MapNeighbor neighbor;
  for (const auto& p : points) {
    const Eigen::Vector3d q = T * p;
    if (!map.nearest(q, neighbor)) {
      sum += cap;
      continue;
    }
    const double r = neighbor.normal.isZero() ? (q - neighbor.point).norm() : neighbor.normal.dot(q - neighbor.point);
    sum += std::min(r * r, cap);
  }
  return sum / static_cast<double>(points.size()) + 1e-6 * offset.norm();
}

struct Best {
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  double cost = 0.0;
};

Best searchGrid(const std::vector<Eigen::Vector3d>& points, const PointMap& map, const Eigen::Isometry3d& guess,
                const Eigen::Vector2d& center, double half_width_m, double step_m, double truncation_m, int& candidates) {
  Best best{center, 1e300};
  const int n = static_cast<int>(std::floor(half_width_m / step_m + 1e-9));
  Eigen::Isometry3d T = guess;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d offset = center + step_m * Eigen::Vector2d(i, j);
      T.translation() = guess.translation() + Eigen::Vector3d(offset.x(), offset.y(), 0.0);
      const double cost = scoreAt(points, map, T, offset, truncation_m);
      ++candidates;
      if (cost < best.cost) best = {offset, cost};
    }
  return best;
}

}  // namespace

TranslationSearchResult searchTranslation(const std::vector<Eigen::Vector3d>& source, const PointMap& map,
                                          const Eigen::Isometry3d& guess, const TranslationSearchConfig& config) {
  TranslationSearchResult result;
  result.T_map_sensor = guess;
  if (source.empty() || map.empty()) return result;
  std::vector<Eigen::Vector3d> points;
  const std::size_t stride = std::max<std::size_t>(1, source.size() / static_cast<std::size_t>(std::max(1, config.max_points)));
  for (std::size_t i = 0; i < source.size(); i += stride) points.push_back(source[i]);
  result.guess_cost = scoreAt(points, map, guess, Eigen::Vector2d::Zero(), config.truncation_m);
  const Best coarse = searchGrid(points, map, guess, Eigen::Vector2d::Zero(), config.radius_m, config.coarse_step_m,
                                 config.truncation_m, result.candidates);
  const Best fine = searchGrid(points, map, guess, coarse.offset, config.coarse_step_m, config.fine_step_m,
                               config.truncation_m, result.candidates);
  const Best& best = fine.cost < coarse.cost ? fine : coarse;
  result.cost = std::min(best.cost, result.guess_cost);
  if (best.cost < result.guess_cost) result.T_map_sensor.translation() += Eigen::Vector3d(best.offset.x(), best.offset.y(), 0.0);
  return result;
}

}  // namespace rivermap::registration
