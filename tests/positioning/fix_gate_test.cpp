// The online wrong-FIX gate on a boat sailing straight at 3 m/s, 10 Hz sweeps, FIX noise 1.5 cm: a wrong fix
// (0.32 m off for 4 s, the simulator's kind) is refused from its first sweep to its last and taken again
// right after; neither a slipped match, nor an odometry that jumps, nor one stuck at zero while the boat
// leaves its pontoon makes a good FIX look wrong; a FIX after a gap is not judged.
#include <gtest/gtest.h>

#include <random>

#include "client/positioning/fix_gate.hpp"

namespace rivermap::positioning {
namespace {

struct Boat {
  std::mt19937 rng{11};
  std::normal_distribution<double> noise{0.0, 0.015};
  static Eigen::Vector3d truthAt(double t) { return {3.0 * t, 0.2 * t, 1.8}; }
  Eigen::Vector3d fixAt(double t) { return truthAt(t) + Eigen::Vector3d(noise(rng), noise(rng), 0.0); }
};

// The wrong offset appears and disappears between two 5 Hz epochs: the sweep between them sees half of it.
Eigen::Vector3d wrongOffsetAt(double t, double from_s, double to_s) {
  const Eigen::Vector3d offset(0.25, 0.2, 0.0);
  if (t < from_s - 0.15 || t > to_s + 0.15) return Eigen::Vector3d::Zero();
  if (t < from_s - 0.05 || t > to_s + 0.05) return 0.5 * offset;
  return offset;
}

TEST(positioning_fix_gate, AWrongFixIsRefusedFromItsJumpToItsEnd) {
  Boat boat;
  FixGate gate;
  int refused_inside = 0, refused_outside = 0, accepted_inside = 0;
  for (int k = 1; k < 300; ++k) {
    const double t = 0.1 * k;
    const bool wrong = t > 9.95 && t < 14.05;
    // The odometry runs free while refusing and drifts 2 cm/s along the track.
    const Eigen::Vector3d drift = gate.refusing() ? Eigen::Vector3d(0.02 * 0.1, 0.0, 0.0) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d predicted = Boat::truthAt(t) + drift;
    const bool ok = gate.accept(t, boat.fixAt(t) + wrongOffsetAt(t, 10.0, 14.0), predicted, true);
    if (wrong && ok) ++accepted_inside;
    if (wrong && !ok) ++refused_inside;
    if (!wrong && !ok) ++refused_outside;
  }
  EXPECT_EQ(accepted_inside, 0);
  EXPECT_EQ(refused_inside, 41);
  // The half-way sweeps at the ends (9.9 s, 14.1 s) and the one after the jump back, whose step still
  // holds its second half (14.2 s).
  EXPECT_LE(refused_outside, 3);
  EXPECT_FALSE(gate.refusing());
}

TEST(positioning_fix_gate, ASlippedMatchDoesNotRefuseAGoodFix) {
  Boat boat;
  FixGate gate;
  for (int k = 1; k < 100; ++k) {
    const double t = 0.1 * k;
    // At 5 s one sweep was matched 0.6 m off; the motion model predicts on from wherever the sweep was put.
    const Eigen::Vector3d slip = k == 50 ? Eigen::Vector3d(0.6, -0.2, 0.0) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d previous = Boat::truthAt(t - 0.1) + slip;
    const Eigen::Vector3d predicted = previous + (Boat::truthAt(t) - Boat::truthAt(t - 0.1));
    EXPECT_TRUE(gate.accept(t, boat.fixAt(t), predicted, true)) << "t " << t;
  }
}

TEST(positioning_fix_gate, AnOdometryThatJumpsDoesNotRefuseAGoodFix) {
  Boat boat;
  FixGate gate;
  for (int k = 1; k < 300; ++k) {
    const double t = 0.1 * k;
    // From 5 s the odometry is 0.5 m off and stays there; the FIX is right and its track smooth.
    const Eigen::Vector3d odometry_error = t >= 5.0 ? Eigen::Vector3d(0.4, 0.3, 0.0) : Eigen::Vector3d::Zero();
    EXPECT_TRUE(gate.accept(t, boat.fixAt(t), Boat::truthAt(t) + odometry_error, true)) << "t " << t;
  }
}

TEST(positioning_fix_gate, AStuckOdometryDoesNotRefuseABoatLeavingItsPontoon) {
  std::mt19937 rng{5};
  std::normal_distribution<double> noise{0.0, 0.015};
  FixGate gate;
  // From rest, 0.5 m/s^2 up to 4 m/s; the odometry holds its forward axis at zero motion.
  const auto along_m = [](double t) { return t < 8.0 ? 0.25 * t * t : 16.0 + 4.0 * (t - 8.0); };
  for (int k = 0; k < 150; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d fix(along_m(t) + noise(rng), noise(rng), 1.8);
    EXPECT_TRUE(gate.accept(t, fix, Eigen::Vector3d(0.0, 0.0, 1.8), true)) << "t " << t;
  }
}

TEST(positioning_fix_gate, AFixAfterAGapIsNotJudged) {
  Boat boat;
  FixGate gate;
  gate.accept(1.0, boat.fixAt(1.0), Boat::truthAt(1.0), true);
  gate.noFix();
  // 30 s later, 2 m from where the drifting odometry puts the boat: the caller re-anchors on it.
  EXPECT_TRUE(gate.accept(31.0, boat.fixAt(31.0) + Eigen::Vector3d(2.0, 0.0, 0.0), Boat::truthAt(31.0), false));
  EXPECT_TRUE(gate.accept(31.1, boat.fixAt(31.1) + Eigen::Vector3d(2.0, 0.0, 0.0),
                          Boat::truthAt(31.1) + Eigen::Vector3d(2.0, 0.0, 0.0), true));
  EXPECT_FALSE(gate.refusing());
}

}  // namespace
}  // namespace rivermap::positioning
