#include "shared/sim/gnss_errors.hpp"

#include <algorithm>
#include <cmath>

namespace rivermap::sim {

namespace {

using nmea::SolutionKind;

/// Open sky over a city river still hides the lowest satellites: below this blocked fraction, no multipath.
constexpr double kOpenSkyBlocked = 0.15;
/// At or above this blocked fraction (a canyon, a deck edge overhead), multipath at its full size.
constexpr double kFullyBlocked = 0.6;

double gaussMarkovPhi(double dt_s, double correlation_time_s) { return std::exp(-dt_s / correlation_time_s); }

void stepGaussMarkov(Eigen::Vector3d& state, double phi, std::normal_distribution<double>& normal, std::mt19937_64& rng) {
  const double drive = std::sqrt(1.0 - phi * phi);
  for (int a = 0; a < 3; ++a) state[a] = phi * state[a] + drive * normal(rng);
}

double uniformIn(const Range& range, double u) { return range[0] + u * (range[1] - range[0]); }

}  // namespace

double multipathExposure(int visible_satellites, int satellites) {
  if (satellites <= 0) return 0.0;
  const double blocked = 1.0 - static_cast<double>(visible_satellites) / satellites;
  return std::clamp((blocked - kOpenSkyBlocked) / (kFullyBlocked - kOpenSkyBlocked), 0.0, 1.0);
}

GnssErrors::GnssErrors(const GnssConfig& config, unsigned seed, std::mt19937_64& noise_rng)
    : config_(config), dt_s_(1.0 / config.rate_hz), noise_rng_(noise_rng), effect_rng_(seed * 2654435761u + 97u) {
  // Stationary from the first epoch. The noise's first draw comes first from the original stream.
  unit_noise_ = Eigen::Vector3d(noise_normal_(noise_rng_), noise_normal_(noise_rng_), noise_normal_(noise_rng_));
  for (Eigen::Vector3d* state : {&unit_multipath_, &unit_float_bias_})
    for (int a = 0; a < 3; ++a) (*state)[a] = effect_normal_(effect_rng_);
}

Eigen::Vector3d GnssErrors::sigmaOf(SolutionKind kind) const {
  const GnssConfig& c = config_;
  switch (kind) {
    case SolutionKind::kRtkFixed: return {c.fix_sigma_horizontal_m, c.fix_sigma_horizontal_m, c.fix_sigma_vertical_m};
    case SolutionKind::kRtkFloat:
      return {c.float_sigma_horizontal_m, c.float_sigma_horizontal_m, c.float_sigma_vertical_m};
    case SolutionKind::kSingle:
      return 2.0 * Eigen::Vector3d(c.dgps_sigma_horizontal_m, c.dgps_sigma_horizontal_m, c.dgps_sigma_vertical_m);
    default: return {c.dgps_sigma_horizontal_m, c.dgps_sigma_horizontal_m, c.dgps_sigma_vertical_m};
  }
}

Eigen::Vector3d GnssErrors::multipathSigmaOf(SolutionKind kind) const {
  double horizontal_m = 0.0;
  switch (kind) {
    case SolutionKind::kNone: break;
    case SolutionKind::kRtkFixed: horizontal_m = config_.multipath_sigma_fix_m; break;
    case SolutionKind::kRtkFloat: horizontal_m = config_.multipath_sigma_float_m; break;
    case SolutionKind::kSingle: horizontal_m = 2.0 * config_.multipath_sigma_dgps_m; break;
    default: horizontal_m = config_.multipath_sigma_dgps_m; break;
  }
  return {horizontal_m, horizontal_m, 1.5 * horizontal_m};  // vertical geometry is weaker
}

GnssEpochError GnssErrors::step(SolutionKind kind, double exposure, bool refixed) {
  stepGaussMarkov(unit_noise_, gaussMarkovPhi(dt_s_, config_.correlation_time_s), noise_normal_, noise_rng_);
  stepGaussMarkov(unit_multipath_, gaussMarkovPhi(dt_s_, config_.multipath_correlation_time_s), effect_normal_,
                  effect_rng_);
  stepGaussMarkov(unit_float_bias_, gaussMarkovPhi(dt_s_, config_.float_bias_correlation_time_s), effect_normal_,
                  effect_rng_);
  stepReportedScale();

  GnssEpochError out;
  const Eigen::Vector3d noise_sigma = sigmaOf(kind);
  const Eigen::Vector3d multipath_sigma = exposure * multipathSigmaOf(kind);
  const bool floating = kind == SolutionKind::kRtkFloat;
  const Eigen::Vector3d bias_sigma =
      floating ? Eigen::Vector3d(config_.float_bias_sigma_m, config_.float_bias_sigma_m, 1.5 * config_.float_bias_sigma_m)
               : Eigen::Vector3d::Zero();
  out.multipath_m = multipath_sigma.cwiseProduct(unit_multipath_);
  out.float_bias_m = bias_sigma.cwiseProduct(unit_float_bias_);
  out.total_m = noise_sigma.cwiseProduct(unit_noise_) + out.multipath_m + out.float_bias_m;
  const Eigen::Vector3d true_sigma =
      (noise_sigma.cwiseAbs2() + multipath_sigma.cwiseAbs2() + bias_sigma.cwiseAbs2()).cwiseSqrt();
  out.true_sigma_horizontal_m = true_sigma.x();
  out.true_sigma_vertical_m = true_sigma.z();
  out.reported_scale = scale_;
  stepWrongFix(kind, refixed, out);
  return out;
}

void GnssErrors::stepWrongFix(SolutionKind kind, bool refixed, GnssEpochError& out) {
  const bool fix = kind == SolutionKind::kRtkFixed;
  const bool at_random = fix && wrong_fix_left_s_ <= 0.0 && unit_(noise_rng_) < config_.wrong_fix_per_hour * dt_s_ / 3600.0;
  const bool at_refix = !at_random && refixed && config_.wrong_refix_probability > 0.0 &&
                        unit_(effect_rng_) < config_.wrong_refix_probability;
  if (at_random || at_refix) {
    std::mt19937_64& rng = at_random ? noise_rng_ : effect_rng_;
    const double magnitude = uniformIn(config_.wrong_fix_offset_m, unit_(rng));
    const double direction = 2.0 * M_PI * unit_(rng);
    wrong_offset_m_ = Eigen::Vector3d(magnitude * std::cos(direction), magnitude * std::sin(direction), 0.5 * magnitude);
    wrong_fix_left_s_ = uniformIn(config_.wrong_fix_duration_s, unit_(rng));
  }
  if (wrong_fix_left_s_ <= 0.0) return;
  wrong_fix_left_s_ -= dt_s_;
  if (fix) out.total_m += wrong_offset_m_, out.wrong_fix = true;
}

void GnssErrors::stepReportedScale() {
  const Range& range = config_.reported_sigma_scale;
  if (range[0] == 1.0 && range[1] == 1.0) return;
  scale_left_s_ -= dt_s_;
  if (scale_left_s_ > 0.0) return;
  scale_ = std::exp(uniformIn({std::log(range[0]), std::log(range[1])}, unit_(effect_rng_)));
  scale_left_s_ = 20.0 + 40.0 * unit_(effect_rng_);
}

}  // namespace rivermap::sim
