#include "client/positioning/match_edge_covariance.hpp"

#include <algorithm>
#include <memory>

namespace rivermap::positioning {

EdgeCovariance matchEdgeCovariance(std::vector<SweepMatchSigmas> sweeps, double sigma_scale) {
  auto shared = std::make_shared<const std::vector<SweepMatchSigmas>>(std::move(sweeps));
  return [shared, sigma_scale](std::size_t i) -> std::optional<Eigen::Matrix<double, 6, 6>> {
    if (i + 1 >= shared->size() || !(*shared)[i + 1].usable) return std::nullopt;
    Eigen::Matrix<double, 6, 1> variance = Eigen::Matrix<double, 6, 1>::Zero();
    for (int a : {0, 1, 5}) {  // x, y, yaw: height, roll and pitch are the level prior's, not the match's
      const double sigma = sigma_scale * std::min((*shared)[i + 1].sigma[static_cast<std::size_t>(a)], kUnseenSigma);
      variance(a) = sigma * sigma;
    }
    return Eigen::Matrix<double, 6, 6>(variance.asDiagonal());
  };
}

}  // namespace rivermap::positioning
