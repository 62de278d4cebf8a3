#include "shared/sim/boat_motion.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kKnot_mps = 1852.0 / 3600.0;
constexpr double kRate_hz = 200.0;

// A smooth bounded signal: two sinusoids with random phases. Its peak rate is 2 pi sum(a_i / T_i).
struct Wave {
  double a1, t1, p1, a2, t2, p2;
  double operator()(double x) const {
    return a1 * std::sin(2.0 * M_PI * x / t1 + p1) + a2 * std::sin(2.0 * M_PI * x / t2 + p2);
  }
};

Wave randomWave(std::mt19937_64& rng, double a1, double t1_lo, double t1_hi, double a2, double t2_lo, double t2_hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {a1 * (0.7 + 0.3 * u(rng)), t1_lo + (t1_hi - t1_lo) * u(rng), 2.0 * M_PI * u(rng),
          a2 * (0.7 + 0.3 * u(rng)), t2_lo + (t2_hi - t2_lo) * u(rng), 2.0 * M_PI * u(rng)};
}

/// Roll and pitch from short waves and passing wakes: two sinusoids each, with periods in the pass's range,
/// under an envelope that swells and fades over about 45 s (wakes come and go).
struct ShortWaves {
  Wave roll, pitch;
  double envelope_period_s = 45.0, envelope_phase = 0.0;

  static ShortWaves draw(std::mt19937_64& rng, const PassConfig& pass) {
    const Range& T = pass.wave_period_s;
    ShortWaves w;
    w.roll = randomWave(rng, 0.8 * pass.wave_roll_deg * kDeg, T[0], T[1], 0.45 * pass.wave_roll_deg * kDeg, T[0], T[1]);
    w.pitch = randomWave(rng, 0.8 * pass.wave_pitch_deg * kDeg, T[0], T[1], 0.45 * pass.wave_pitch_deg * kDeg, T[0], T[1]);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    w.envelope_period_s = 35.0 + 20.0 * u(rng);
    w.envelope_phase = 2.0 * M_PI * u(rng);
    return w;
  }
  double envelope(double t) const { return 0.65 + 0.35 * std::sin(2.0 * M_PI * t / envelope_period_s + envelope_phase); }
};

}  // namespace

double Route::widthAt(double s_m) const {
  if (width_m.empty()) return 0.0;
  const double step = width_m.size() > 1 ? path.length_m() / static_cast<double>(width_m.size() - 1) : 0.0;
  if (!(step > 0.0) || !std::isfinite(s_m)) return width_m[0];
  // Interpolated: the wander is a fraction of the width, so a width that stepped would step the boat sideways.
  const double u = std::clamp(s_m / step, 0.0, static_cast<double>(width_m.size() - 1));
  const size_t i = std::min(width_m.size() - 2, static_cast<size_t>(u));
  return width_m[i] + (u - static_cast<double>(i)) * (width_m[i + 1] - width_m[i]);
}

Route buildRoute(const World& world, const PassConfig& pass) {
  std::vector<Eigen::Vector2d> joined;
  std::vector<double> widths;
  for (const auto& leg : pass.route) {
    const Reach& reach = world.reach(leg.reach);
    const double length = reach.centerline.length_m();
    if (std::min(leg.from_s_m, leg.to_s_m) < 0.0 || std::max(leg.from_s_m, leg.to_s_m) > length + 1e-6)
      throw InputError("pass '" + pass.name + "': leg on reach '" + leg.reach + "' leaves the reach (length " +
                       std::to_string(length) + " m)");
    const double step = leg.to_s_m >= leg.from_s_m ? 1.0 : -1.0;
    for (double s = leg.from_s_m; step * (leg.to_s_m - s) >= 0.0; s += step) {
      joined.push_back(reach.centerline.pointAt(s));
      widths.push_back(reach.widthAt(s));
    }
  }
  // Round the corners between legs: a moving average over +-12 m keeps the path inside the junction.
  constexpr int kHalfWindow = 12;
  std::vector<Eigen::Vector2d> smooth(joined.size());
  for (size_t i = 0; i < joined.size(); ++i) {
    const int n = static_cast<int>(joined.size());
    const int reach_out = std::min({kHalfWindow, static_cast<int>(i), n - 1 - static_cast<int>(i)});
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k = -reach_out; k <= reach_out; ++k) sum += joined[static_cast<size_t>(static_cast<int>(i) + k)];
    smooth[i] = sum / (2 * reach_out + 1);
  }
  Route route;
  route.path = Polyline::smoothThrough(smooth, 1.0);
  route.width_m.resize(route.path.points().size());
  for (size_t i = 0; i < route.width_m.size(); ++i)
    route.width_m[i] = widths[std::min(widths.size() - 1, i * widths.size() / std::max<size_t>(1, route.width_m.size()))];
  return route;
}

namespace {

// The speed along the route over time: cruise within the pass's range, a rest before leaving, stops with a
// slow turn on the spot, and acceleration / braking limits. One step per simulation tick.
class SpeedGovernor {
 public:
  SpeedGovernor(const PassConfig& pass, double route_length_m, std::mt19937_64& rng)
      : pass_(pass), length_m_(route_length_m), stops_(pass.stops),
        v_mid_(0.5 * (pass.speed_kn[0] + pass.speed_kn[1]) * kKnot_mps),
        v_amp_(0.5 * (pass.speed_kn[1] - pass.speed_kn[0]) * kKnot_mps),
        cruise_(randomWave(rng, 0.7, 60.0, 120.0, 0.3, 20.0, 40.0)),  // in [-1, 1]
        v_(pass.start_speed_kn < 0.0 ? v_mid_ : pass.start_speed_kn * kKnot_mps) {
    std::sort(stops_.begin(), stops_.end(), [](const auto& a, const auto& b) { return a.at_fraction < b.at_fraction; });
  }

  /// Advances to time t at route position s; returns the speed [m/s] and sets the turn on the spot [rad].
  double step(double t, double s, double dt, double& turn_rad) {
    turn_rad = 0.0;
    if (t < pass_.rest_s) return v_ = 0.0;
    double target_v = v_mid_ + v_amp_ * cruise_(t);
    if (next_stop_ < stops_.size()) {
      const StopConfig& stop = stops_[next_stop_];
      if (stop_elapsed_s_ >= 0.0) {
        stop_elapsed_s_ += dt;
        // Slow turn on the spot: out over the first half of the stop, back over the second.
        turn_rad = stop.turn_deg * kDeg * std::sin(M_PI * std::clamp(stop_elapsed_s_ / stop.duration_s, 0.0, 1.0));
        if (stop_elapsed_s_ >= stop.duration_s) stop_elapsed_s_ = -1.0, ++next_stop_;
        return v_ = 0.0;
      }
      const double stop_s = stop.at_fraction * length_m_;
      if (stop_s - s <= v_ * v_ / (2.0 * pass_.braking_mps2)) {
        target_v = 0.0;
        if (v_ < 0.05 || s >= stop_s) {
          stop_elapsed_s_ = 0.0;
          return v_ = 0.0;
        }
      }
    }
    const double max_dv = (target_v < v_ ? pass_.braking_mps2 : pass_.acceleration_mps2) * dt;
    v_ += std::clamp(target_v - v_, -max_dv, max_dv);
    return v_;
  }

 private:
  const PassConfig& pass_;
  double length_m_;
  std::vector<StopConfig> stops_;
  double v_mid_, v_amp_;
  Wave cruise_;
  double v_;
  std::size_t next_stop_ = 0;
  double stop_elapsed_s_ = -1.0;  // < 0: not stopped
};

}  // namespace

BoatTrajectory BoatTrajectory::generate(const Route& route, const PassConfig& pass, double start_stamp_s, unsigned seed) {
  std::mt19937_64 rng(seed);
  const double length = route.path.length_m();
  SpeedGovernor speed(pass, length, rng);
  const Wave wander = randomWave(rng, 0.65, 160.0, 300.0, 0.35, 50.0, 90.0);   // over distance, in [-1, 1]
  // Roll/pitch: <= 2.6 deg with a peak rate of ~1.4 deg/s (0.28 deg per 0.2 s), as the paper observed.
  const Wave roll = randomWave(rng, 1.9 * kDeg, 17.0, 22.0, 0.7 * kDeg, 9.0, 12.0);
  const Wave pitch = randomWave(rng, 1.6 * kDeg, 18.0, 24.0, 0.6 * kDeg, 9.0, 13.0);
  const Wave yaw_wiggle = randomWave(rng, 1.2 * kDeg, 20.0, 35.0, 0.4 * kDeg, 8.0, 12.0);
  // Crab: drawn after the others, so a pass without crab keeps the motion it had before crab existed.
  const Wave crab_wave = randomWave(rng, 0.7, 60.0, 120.0, 0.3, 40.0, 60.0);  // in [-1, 1]
  const double crab_mid = 0.5 * (pass.crab_deg[0] + pass.crab_deg[1]) * kDeg;
  const double crab_amp = 0.5 * (pass.crab_deg[1] - pass.crab_deg[0]) * kDeg;
  // Short waves from a stream of their own, so a pass without them keeps the motion it had before.
  std::mt19937_64 wave_rng(seed * 0x9E3779B97F4A7C15ull + 3u);
  const ShortWaves waves = ShortWaves::draw(wave_rng, pass);

  const auto body_xy = [&](double at) {
    return Eigen::Vector2d(route.path.pointAt(at) +
                           pass.lateral_wander_fraction * route.widthAt(at) * wander(at) * route.path.normalAt(at));
  };
  BoatTrajectory trajectory;
  const double dt = 1.0 / kRate_hz;
  double s = 0.0, t = 0.0;
  while (s < length) {
    double turn_rad = 0.0;
    const double v = speed.step(t, s, dt, turn_rad);
    const double amplitude = pass.lateral_wander_fraction * route.widthAt(s);
    const double lateral_slope = amplitude * (wander(s + 0.5) - wander(s - 0.5));
    // Metres over ground per metre of route: the wander and bends stretch the path, and v is the boat's speed.
    const double s_a = std::max(0.0, s - 0.5), s_b = std::min(length, s + 0.5);
    const double stretch = s_b - s_a > 1e-6 ? (body_xy(s_b) - body_xy(s_a)).norm() / (s_b - s_a) : 1.0;
    const double crab_rad = crab_mid + crab_amp * crab_wave(t);
    const double yaw = route.path.headingAt(s) + std::atan(lateral_slope) + yaw_wiggle(t) + turn_rad + crab_rad;
    const Eigen::Vector2d xy = body_xy(s);

    BoatSample sample;
    sample.stamp_s = start_stamp_s + t;
    sample.position_m = Eigen::Vector3d(xy.x(), xy.y(), pass.water_level_m + 0.02 * std::sin(2.0 * M_PI * t / 3.1));
    sample.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(pitch(t) + waves.envelope(t) * waves.pitch(t), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(roll(t) + waves.envelope(t) * waves.roll(t), Eigen::Vector3d::UnitX());
    sample.travelled_m = s;
    sample.speed_mps = v;
    sample.crab_rad = crab_rad;
    trajectory.samples_.push_back(sample);
    s += v * dt / std::max(stretch, 0.1);
    t += dt;
  }
  return trajectory;
}

size_t BoatTrajectory::indexBefore(double stamp_s) const {
  const double u = (stamp_s - samples_.front().stamp_s) * rate_hz_;
  return std::min(samples_.size() - 2, static_cast<size_t>(std::max(0.0, u)));
}

Eigen::Isometry3d BoatTrajectory::T_map_body(double stamp_s) const {
  const size_t i = indexBefore(stamp_s);
  const BoatSample &a = samples_[i], &b = samples_[i + 1];
  const double u = std::clamp((stamp_s - a.stamp_s) * rate_hz_, 0.0, 1.0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = a.orientation.slerp(u, b.orientation).toRotationMatrix();
  T.translation() = a.position_m + u * (b.position_m - a.position_m);
  return T;
}

Eigen::Vector3d BoatTrajectory::velocity_mps(double stamp_s) const {
  const size_t i = indexBefore(stamp_s);
  return (samples_[i + 1].position_m - samples_[i].position_m) * rate_hz_;
}

double BoatTrajectory::travelled_m(double stamp_s) const {
  const size_t i = indexBefore(stamp_s);
  const double u = std::clamp((stamp_s - samples_[i].stamp_s) * rate_hz_, 0.0, 1.0);
  return samples_[i].travelled_m + u * (samples_[i + 1].travelled_m - samples_[i].travelled_m);
}

}  // namespace rivermap::sim
