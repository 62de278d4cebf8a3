#pragma once
// The error processes of the simulated GNSS receiver, one epoch at a time:
//  - the receiver noise: first-order Gauss-Markov with the solution kind's sigma (correlation_time_s);
//  - multipath: a slower Gauss-Markov process whose size grows with the blocked part of the sky, i.e. near
//    walls, facades and under deck edges, where reflected signals are received (metres for single / DGPS,
//    decimetres for FLOAT, centimetres to decimetres in FIX);
//  - the FLOAT bias: a slowly wandering offset while the ambiguities float (not white noise);
//  - wrong FIX: ambiguities resolved to the wrong integers, at random in FIX and, more often, right at a re-fix;
//  - the reported sigma (GST): the true sigma times a factor that is redrawn every 20-60 s (log-uniform in
//    reported_sigma_scale), so the receiver is sometimes optimistic, sometimes pessimistic.
// The receiver noise and the wrong FIX at random draw from the caller's generator in the order they always did,
// so a scenario with the new effects off gives the same files as before they existed.
#include <Eigen/Core>
#include <random>

#include "shared/nmea/gnss_fix.hpp"
#include "shared/sim/scenario.hpp"

namespace rivermap::sim {

struct GnssEpochError {
  Eigen::Vector3d total_m = Eigen::Vector3d::Zero();      ///< reported minus true position (without timing)
  Eigen::Vector3d multipath_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d float_bias_m = Eigen::Vector3d::Zero();
  double true_sigma_horizontal_m = 0.0;  ///< per axis, of all the processes but a wrong FIX
  double true_sigma_vertical_m = 0.0;
  double reported_scale = 1.0;           ///< reported sigma / true sigma
  bool wrong_fix = false;
};

/// 0 in open sky, 1 where at least `kFullyBlocked` of the constellation is hidden: what drives multipath.
double multipathExposure(int visible_satellites, int satellites);

class GnssErrors {
 public:
  GnssErrors(const GnssConfig& config, unsigned seed, std::mt19937_64& noise_rng);

  /// The error at the next epoch (every 1 / rate_hz). `refixed`: FIX at this epoch and not at the previous one.
  GnssEpochError step(nmea::SolutionKind kind, double exposure, bool refixed);

 private:
  Eigen::Vector3d sigmaOf(nmea::SolutionKind kind) const;            ///< receiver noise, x y z
  Eigen::Vector3d multipathSigmaOf(nmea::SolutionKind kind) const;   ///< at exposure 1, x y z
  void stepWrongFix(nmea::SolutionKind kind, bool refixed, GnssEpochError& out);
  void stepReportedScale();

  GnssConfig config_;
  double dt_s_;
  std::mt19937_64& noise_rng_;  ///< the receiver noise and the random wrong FIX (the original streams)
  std::mt19937_64 effect_rng_;  ///< multipath, FLOAT bias, wrong re-fix, reported scale
  // One distribution per generator: a normal distribution keeps the second value of each pair it draws.
  std::normal_distribution<double> noise_normal_{0.0, 1.0}, effect_normal_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  Eigen::Vector3d unit_noise_, unit_multipath_, unit_float_bias_;
  double wrong_fix_left_s_ = 0.0;
  Eigen::Vector3d wrong_offset_m_ = Eigen::Vector3d::Zero();
  double scale_ = 1.0, scale_left_s_ = 0.0;
};

}  // namespace rivermap::sim
