#include "client/positioning/least_squares_adjustment.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>

#include "shared/core/input_error.hpp"

namespace rivermap::positioning {
namespace {

using Matrix4d = Eigen::Matrix4d;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using nmea::SolutionKind;

/// d Rz(theta) / d theta = S Rz(theta) = Rz(theta) S.
const Eigen::Matrix3d kS = (Eigen::Matrix3d() << 0, -1, 0, 1, 0, 0, 0, 0, 0).finished();

struct OdometryEdge {
  std::size_t i = 0, j = 0;  ///< nodes
  Eigen::Vector3d t = Eigen::Vector3d::Zero();  ///< translation in node i's LiDAR frame
  Matrix4d information = Matrix4d::Identity();  ///< over [tx ty tz yaw]
};

struct GnssEdge {
  std::size_t obs = 0, node = 0;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< antenna at the epoch minus the node's LiDAR, odom frame
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  Eigen::Vector3d sqrt_info = Eigen::Vector3d::Ones();  ///< 1 / sigma per axis
};

struct Problem {
  std::vector<std::size_t> node_frame;
  std::vector<OdometryEdge> odometry;
  std::vector<GnssEdge> gnss;
  Eigen::VectorXd x0;  ///< the starting state, also the prior's mean for node 0
};

std::vector<std::size_t> nodeFrames(std::size_t frames, std::size_t every) {
  std::vector<std::size_t> nodes;
  for (std::size_t i = 0; i < frames; i += std::max<std::size_t>(every, 1)) nodes.push_back(i);
  if (nodes.back() != frames - 1) nodes.push_back(frames - 1);
  return nodes;
}

Matrix6d defaultEdgeInformation(const OdometryFrame& a, const OdometryFrame& b, const LeastSquaresSettings& s) {
  const Eigen::Isometry3d rel = a.T_odom_lidar.inverse() * b.T_odom_lidar;
  const double dist = rel.translation().norm();
  const double turn = std::abs(wrapAngle(yawOf(b.T_odom_lidar.linear()) - yawOf(a.T_odom_lidar.linear())));
  const double st = std::max(s.min_sigma_m, s.odometry_sigma_per_m * dist);
  const double sz = std::max(s.min_sigma_m, s.vertical_sigma_per_m * dist);
  const double sr = std::max(s.min_sigma_rad, s.yaw_sigma_per_m * dist + s.yaw_sigma_per_rad * turn);
  Eigen::Matrix<double, 6, 1> d;
  d << 1 / (st * st), 1 / (st * st), 1 / (sz * sz), 1 / (sr * sr), 1 / (sr * sr), 1 / (sr * sr);
  return d.asDiagonal();
}

/// The frame edges between two nodes, their covariances rotated into the first node's frame and summed,
/// then marginalised to [t, yaw] (rows 0, 1, 2, 5).
Matrix4d edgeInformation(const OdometryTrajectory& odo, std::size_t fa, std::size_t fb, const LeastSquaresSettings& s) {
  Matrix6d cov = Matrix6d::Zero();
  for (std::size_t m = fa; m < fb; ++m) {
    Matrix6d edge_cov = defaultEdgeInformation(odo[m], odo[m + 1], s).ldlt().solve(Matrix6d::Identity());
    if (s.edge_covariance)
      if (const std::optional<Matrix6d> matched = s.edge_covariance(m)) edge_cov += *matched;
    Matrix6d J = Matrix6d::Zero();
    const Eigen::Matrix3d R = odo[fa].T_odom_lidar.linear().transpose() * odo[m].T_odom_lidar.linear();
    J.topLeftCorner<3, 3>() = R;
    J.bottomRightCorner<3, 3>() = R;
    cov += J * edge_cov * J.transpose();
  }
  const int idx[4] = {0, 1, 2, 5};
  Matrix4d marginal;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) marginal(r, c) = cov(idx[r], idx[c]);
  return marginal.ldlt().solve(Matrix4d::Identity());
}


std::size_t nearestNode(const OdometryTrajectory& odo, const std::vector<std::size_t>& nodes, double t) {
  const auto it = std::lower_bound(nodes.begin(), nodes.end(), t,
                                   [&](std::size_t f, double s) { return odo[f].stamp_s < s; });
  std::size_t k = static_cast<std::size_t>(it - nodes.begin());
  if (k == nodes.size()) return nodes.size() - 1;
  if (k > 0 && t - odo[nodes[k - 1]].stamp_s < odo[nodes[k]].stamp_s - t) --k;
  return k;
}

Problem buildProblem(const OdometryTrajectory& odo, const std::vector<GnssObservation>& obs,
                     const std::vector<bool>& rejected, const Extrinsics& extrinsics, const Trajectory& start,
                     const LeastSquaresSettings& s) {
  Problem pb;
  pb.node_frame = nodeFrames(odo.size(), s.keyframe_every);
  const std::size_t n = pb.node_frame.size();
  pb.x0.resize(static_cast<Eigen::Index>(4 * n));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t f = pb.node_frame[k];
    const Eigen::Isometry3d& T = start[f].T_map_frame;
    pb.x0.segment<3>(static_cast<Eigen::Index>(4 * k)) = T.translation();
    pb.x0(static_cast<Eigen::Index>(4 * k + 3)) = yawOf(T.linear() * odo[f].T_odom_lidar.linear().transpose());
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const std::size_t fa = pb.node_frame[k], fb = pb.node_frame[k + 1];
    const Eigen::Isometry3d& A = odo[fa].T_odom_lidar;
    pb.odometry.push_back({k, k + 1, A.linear().transpose() * (odo[fb].T_odom_lidar.translation() - A.translation()),
                           edgeInformation(odo, fa, fb, s)});
  }
  const Eigen::Vector3d v = extrinsics.antennaInLidar_m();
  for (std::size_t j = 0; j < obs.size(); ++j) {
    const GnssObservation& o = obs[j];
    if (!s.kinds.accepts(o.kind) || (s.exclude_rejected_fix && rejected[j])) continue;
    if (o.stamp_s < odo.front().stamp_s || o.stamp_s > odo.back().stamp_s) continue;
    const std::size_t k = nearestNode(odo, pb.node_frame, o.stamp_s);
    const double scale = o.kind == SolutionKind::kRtkFloat ? s.float_sigma_scale : 1.0;
    const Eigen::Vector3d w = odometryPoseAt(odo, o.stamp_s) * v - odo[pb.node_frame[k]].T_odom_lidar.translation();
    pb.gnss.push_back({j, k, w, o.p_map_antenna,
                       Eigen::Vector3d(1 / o.sigma_horizontal_m, 1 / o.sigma_horizontal_m, 1 / o.sigma_vertical_m) / scale});
  }
  return pb;
}

/// rho(e^2) and its derivative (the IRLS weight) for a whitened squared norm.
std::pair<double, double> robust(double e2, RobustLoss loss, double c) {
  switch (loss) {
    case RobustLoss::kNone: return {e2, 1.0};
    case RobustLoss::kHuber: {
      const double e = std::sqrt(e2);
      return e <= c ? std::pair{e2, 1.0} : std::pair{2 * c * e - c * c, c / e};
    }
    case RobustLoss::kCauchy: return {c * c * std::log1p(e2 / (c * c)), 1.0 / (1.0 + e2 / (c * c))};
  }
  return {e2, 1.0};
}

struct Linearization {
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd g;
  double cost = 0.0;
};

/// Adds J^T W J and J^T W r over the unknowns `idx` (columns of J). Every entry, zeros too: the sparsity
/// pattern must stay the same across iterations (analyzed once).
template <int R, int C>
void addTerm(Linearization& lin, const std::array<int, C>& idx, const Eigen::Matrix<double, R, C>& J,
             const Eigen::Matrix<double, R, R>& W, const Eigen::Matrix<double, R, 1>& r) {
  const Eigen::Matrix<double, C, C> H = J.transpose() * W * J;
  const Eigen::Matrix<double, C, 1> g = J.transpose() * W * r;
  for (int a = 0; a < C; ++a) {
    lin.g(idx[a]) += g(a);
    for (int b = 0; b < C; ++b) lin.triplets.emplace_back(idx[a], idx[b], H(a, b));
  }
}

/// Odometry edges over [node i, node j, scale bias, yaw-rate bias]; the biases are the odometry's systematic
/// drift (too long by a factor 1 + lambda, turning beta rad per metre), which a random-walk weight alone
/// would leave to bend the trajectory.
void linearizeOdometry(const Problem& pb, const OdometryTrajectory& odo, const Eigen::VectorXd& x,
                       const LeastSquaresSettings& s, Linearization& lin, std::vector<double>* weights) {
  const bool biases = s.estimate_odometry_bias;
  const int nb = static_cast<int>(x.size()) - 2;
  const double lambda = biases ? x(nb) : 0.0, beta = biases ? x(nb + 1) : 0.0;
  for (std::size_t k = 0; k < pb.odometry.size(); ++k) {
    const OdometryEdge& e = pb.odometry[k];
    const int i = static_cast<int>(4 * e.i), j = static_cast<int>(4 * e.j);
    const Eigen::Vector3d dp = x.segment<3>(j) - x.segment<3>(i);
    const double ti = x(i + 3), tj = x(j + 3);
    const Eigen::Matrix3d Ro = odo[pb.node_frame[e.i]].T_odom_lidar.linear();
    const Eigen::Matrix3d A = Ro.transpose() * rotZ(ti).transpose();
    const double d = e.t.norm();
    Eigen::Vector4d r;
    r << A * dp - (1.0 + lambda) * e.t, tj - ti - beta * d;
    Eigen::Matrix<double, 4, 10> J = Eigen::Matrix<double, 4, 10>::Zero();
    J.block<3, 3>(0, 0) = -A;
    J.block<3, 1>(0, 3) = Ro.transpose() * (-kS) * rotZ(ti).transpose() * dp;
    J.block<3, 3>(0, 4) = A;
    J(3, 3) = -1.0;
    J(3, 7) = 1.0;
    if (biases) {
      J.block<3, 1>(0, 8) = -e.t;
      J(3, 9) = -d;
    }
    const auto [rho, weight] = robust(r.dot(e.information * r), s.odometry_loss, s.odometry_loss_scale);
    const Matrix4d W = weight * e.information;
    const std::array<int, 10> idx = {i, i + 1, i + 2, i + 3, j, j + 1, j + 2, j + 3, biases ? nb : 0, biases ? nb + 1 : 0};
    if (biases) addTerm<4, 10>(lin, idx, J, W, r);
    else {
      const std::array<int, 8> idx8 = {i, i + 1, i + 2, i + 3, j, j + 1, j + 2, j + 3};
      addTerm<4, 8>(lin, idx8, J.leftCols<8>(), W, r);
    }
    lin.cost += 0.5 * rho;
    if (weights) (*weights)[k] = weight;
  }
}

void linearizeGnss(const Problem& pb, const Eigen::VectorXd& x, const LeastSquaresSettings& s, Linearization& lin,
                   std::vector<double>* weights) {
  for (const GnssEdge& e : pb.gnss) {
    const Eigen::Index at = static_cast<Eigen::Index>(4 * e.node);
    const Eigen::Matrix3d Rz = rotZ(x(at + 3));
    const Eigen::Vector3d r = (x.segment<3>(at) + Rz * e.w - e.z).cwiseProduct(e.sqrt_info);
    const auto [rho, weight] = robust(r.squaredNorm(), s.loss, s.loss_scale);
    Eigen::Matrix<double, 3, 4> J;
    J.leftCols<3>() = e.sqrt_info.asDiagonal();
    J.col(3) = (kS * Rz * e.w).cwiseProduct(e.sqrt_info);
    const int a = static_cast<int>(at);
    addTerm<3, 4>(lin, {a, a + 1, a + 2, a + 3}, J, weight * Eigen::Matrix3d::Identity(), r);
    lin.cost += 0.5 * rho;
    if (weights) (*weights)[e.obs] = weight;
  }
}

/// A weak prior on the first node keeps the system regular when GNSS leaves the gauge open; the biases get
/// a prior of their own (settings' sigmas) so that a pass without GNSS does not invent them.
void addPrior(const Problem& pb, const Eigen::VectorXd& x, bool biases, const LeastSquaresSettings& s,
              Linearization& lin) {
  constexpr double kInformation = 1e-6;
  for (int k = 0; k < 4; ++k) {
    lin.triplets.emplace_back(k, k, kInformation);
    lin.g(k) += kInformation * (x(k) - pb.x0(k));
  }
  if (!biases) return;
  const int nb = static_cast<int>(x.size()) - 2;
  const double w_scale = 1.0 / (s.scale_bias_sigma * s.scale_bias_sigma);
  // A zero sigma holds the yaw drift at zero (a stiff prior keeps the unknowns and the sparsity the same).
  const double w_yaw = s.yaw_bias_sigma_rad_per_m > 0.0 ? 1.0 / (s.yaw_bias_sigma_rad_per_m * s.yaw_bias_sigma_rad_per_m) : 1e16;
  lin.triplets.emplace_back(nb, nb, w_scale);
  lin.triplets.emplace_back(nb + 1, nb + 1, w_yaw);
  lin.g(nb) += w_scale * x(nb);
  lin.g(nb + 1) += w_yaw * x(nb + 1);
  lin.cost += 0.5 * (w_scale * x(nb) * x(nb) + w_yaw * x(nb + 1) * x(nb + 1));
}

Linearization linearize(const Problem& pb, const OdometryTrajectory& odo, const Eigen::VectorXd& x,
                        const LeastSquaresSettings& s, std::vector<double>* gnss_weights,
                        std::vector<double>* odometry_weights = nullptr) {
  Linearization lin;
  lin.g = Eigen::VectorXd::Zero(x.size());
  lin.triplets.reserve(pb.odometry.size() * 64 + pb.gnss.size() * 16 + 16);
  linearizeOdometry(pb, odo, x, s, lin, odometry_weights);
  linearizeGnss(pb, x, s, lin, gnss_weights);
  addPrior(pb, x, s.estimate_odometry_bias, s, lin);
  return lin;
}

/// Node poses back to every frame: between two nodes, the odometry from each blended linearly.
Trajectory framePoses(const Problem& pb, const OdometryTrajectory& odo, const Eigen::VectorXd& x) {
  Trajectory out(odo.size());
  for (std::size_t k = 0; k + 1 < pb.node_frame.size() || k == 0; ++k) {
    const std::size_t ka = k, kb = std::min(k + 1, pb.node_frame.size() - 1);
    const std::size_t fa = pb.node_frame[ka], fb = pb.node_frame[kb];
    const Eigen::Index a = static_cast<Eigen::Index>(4 * ka), b = static_cast<Eigen::Index>(4 * kb);
    for (std::size_t f = fa; f <= fb; ++f) {
      const double u = fb > fa ? static_cast<double>(f - fa) / static_cast<double>(fb - fa) : 0.0;
      const Eigen::Vector3d o = odo[f].T_odom_lidar.translation();
      const Eigen::Vector3d from_a = x.segment<3>(a) + rotZ(x(a + 3)) * (o - odo[fa].T_odom_lidar.translation());
      const Eigen::Vector3d from_b = x.segment<3>(b) + rotZ(x(b + 3)) * (o - odo[fb].T_odom_lidar.translation());
      const double yaw = x(a + 3) + u * wrapAngle(x(b + 3) - x(a + 3));
      out[f].stamp_s = odo[f].stamp_s;
      out[f].T_map_frame.linear() = rotZ(yaw) * odo[f].T_odom_lidar.linear();
      out[f].T_map_frame.translation() = (1.0 - u) * from_a + u * from_b;
    }
    if (pb.node_frame.size() == 1) break;
  }
  return out;
}

/// One adjustment: the wrong-FIX flags and the start from the paper's trajectory (or from `start_poses`),
/// then Gauss-Newton with the robust weights re-evaluated every iteration.
LeastSquaresResult adjustOnce(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                              const Extrinsics& extrinsics, const LeastSquaresSettings& settings,
                              const Trajectory* start_poses = nullptr) {
  LeastSquaresResult result;
  const OfflineResult start = paperOfflineTrajectory(odometry, observations, extrinsics, settings.initial);
  result.rejected_fix = start.rejected_fix;
  const Problem pb = buildProblem(odometry, observations, start.rejected_fix, extrinsics,
                                  start_poses ? *start_poses : start.poses, settings);
  result.nodes = pb.node_frame.size();
  result.gnss_used = pb.gnss.size();
  result.gnss_weight.assign(observations.size(), 0.0);

  Eigen::VectorXd x = pb.x0;
  if (settings.estimate_odometry_bias) {
    x.conservativeResize(x.size() + 2);
    x.tail<2>().setZero();
  }
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  for (int it = 0; it < settings.max_iterations; ++it) {
    const Linearization lin = linearize(pb, odometry, x, settings, nullptr);
    if (it == 0) result.initial_cost = lin.cost;
    Eigen::SparseMatrix<double> H(n, n);
    H.setFromTriplets(lin.triplets.begin(), lin.triplets.end());
    if (it == 0) solver.analyzePattern(H);
    solver.factorize(H);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = solver.solve(-lin.g);
    x += dx;
    result.iterations = it + 1;
    if (dx.cwiseAbs().maxCoeff() < settings.tolerance_m) break;
  }
  result.odometry_weight.assign(pb.odometry.size(), 1.0);
  result.final_cost = linearize(pb, odometry, x, settings, &result.gnss_weight, &result.odometry_weight).cost;
  result.poses = framePoses(pb, odometry, x);
  if (settings.estimate_odometry_bias) {
    result.scale_bias = x(x.size() - 2);
    result.yaw_bias_rad_per_m = x(x.size() - 1);
  }
  return result;
}

/// The stamps where the adjustment let an odometry edge go: the first sweep of each slipped edge.
std::vector<double> slipStamps(const LeastSquaresResult& r, const OdometryTrajectory& odo, const LeastSquaresSettings& s) {
  const std::vector<std::size_t> nodes = nodeFrames(odo.size(), s.keyframe_every);
  std::vector<double> stamps;
  for (std::size_t k = 0; k < r.odometry_weight.size(); ++k)
    if (r.odometry_weight[k] < s.slip_weight) stamps.push_back(odo[nodes[k]].stamp_s);
  return stamps;
}

}  // namespace

LeastSquaresResult adjustLeastSquares(const OdometryTrajectory& odometry, const std::vector<GnssObservation>& observations,
                                      const Extrinsics& extrinsics, const LeastSquaresSettings& settings) {
  if (odometry.empty()) return {};
  LeastSquaresResult first = adjustOnce(odometry, observations, extrinsics, settings);
  // The start's wrong-FIX rejection trusted the odometry across its slips, so every FIX after a slip looked
  // like a jump; once the adjustment has let a slip go, the FIX are judged again with the odometry broken there.
  const std::vector<double> slips = slipStamps(first, odometry, settings);
  if (slips.empty() || !settings.exclude_rejected_fix || !settings.initial.reject_wrong_fix) return first;
  LeastSquaresSettings again = settings;
  auto& breaks = again.initial.wrong_fix.odometry_breaks_s;
  breaks.insert(breaks.end(), slips.begin(), slips.end());
  // Started from the first solution, which already put each slip on its own edge (the paper's traverse
  // over the FIX now believed would spread it over the gap, and the loss could settle on another edge).
  LeastSquaresResult second = adjustOnce(odometry, observations, extrinsics, again, &first.poses);
  second.slips_s = slips;
  return second;
}

}  // namespace rivermap::positioning
