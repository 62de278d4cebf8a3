#include "shared/registration/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace rivermap::registration {

DegeneracyReport analyzeDegeneracy(const Eigen::Matrix<double, 6, 6>& H, std::size_t count, const DegeneracyConfig& config) {
  DegeneracyReport report;
  if (count == 0) {  // nothing constrains anything
    report.axis_degenerate.fill(true);
    report.degenerate_directions = 6;
    report.projection.setZero();
    return report;
  }
  // Scale rotations to metres so that translation and rotation eigenvalues are comparable.
  Eigen::Matrix<double, 6, 1> scale;
  scale << 1, 1, 1, config.rotation_scale_m, config.rotation_scale_m, config.rotation_scale_m;
  const Eigen::Matrix<double, 6, 6> S = scale.cwiseInverse().asDiagonal();
  const Eigen::Matrix<double, 6, 6> Hs = S * H * S;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> solver(Hs);
  report.eigenvalues = solver.eigenvalues();
  Eigen::Matrix<double, 6, 6> keep = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Matrix<double, 6, 1> v = solver.eigenvectors().col(k);
    if (report.eigenvalues(k) < config.min_information) {
      ++report.degenerate_directions;
      for (int a = 0; a < 6; ++a) report.axis_degenerate[static_cast<size_t>(a)] = report.axis_degenerate[static_cast<size_t>(a)] || v(a) * v(a) > 0.5;
    } else {
      keep += v * v.transpose();
    }
  }
  for (int a = 0; a < 6; ++a) report.axis_information[static_cast<size_t>(a)] = Hs(a, a) / static_cast<double>(count);
  // The projection acts on unscaled updates: map into the scaled space, project, map back.
  // Scaled variables are delta_s = S^-1 delta, so the projection of delta is S K S^-1.
  report.projection = S * keep * S.inverse();
  return report;
}

}  // namespace rivermap::registration
