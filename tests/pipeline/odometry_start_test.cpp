// Where the odometry starts and what it knows of its motion there: the first FIX baseline with the FIX track's
// step; a receiver without FIX gives its speed over ground and course; nothing gives "unknown", not zero.
// GNSS epochs at 5 Hz of a boat sailing east-north-east at 3 m/s, sweeps at 10 Hz.
#include <gtest/gtest.h>

#include <cmath>

#include "client/pipeline/odometry_start.hpp"

namespace rivermap::pipeline {
namespace {

constexpr double kHeading_rad = 0.3;

std::vector<positioning::GnssObservation> epochs(nmea::SolutionKind kind, bool with_speed) {
  std::vector<positioning::GnssObservation> out;
  for (int k = 0; k < 50; ++k) {
    positioning::GnssObservation o;
    o.stamp_s = 100.0 + 0.2 * k;
    o.p_map_antenna = Eigen::Vector3d(std::cos(kHeading_rad), std::sin(kHeading_rad), 0.0) * 3.0 * (o.stamp_s - 100.0) +
                      Eigen::Vector3d(0, 0, 2.4);
    o.kind = kind;
    o.sigma_horizontal_m = 0.02;
    o.speed_mps = with_speed ? 3.0 : std::nan("");
    o.course_rad = with_speed ? kHeading_rad : std::nan("");
    out.push_back(o);
  }
  return out;
}

std::vector<double> sweeps() {
  std::vector<double> s;
  for (int k = 0; k < 100; ++k) s.push_back(100.05 + 0.1 * k);
  return s;
}

TEST(pipeline_odometry_start, AFixBaselineStartsWithTheFixTracksStep) {
  const auto start = findOdometryStart(sweeps(), 0, epochs(nmea::SolutionKind::kRtkFixed, false), {}, false);
  ASSERT_TRUE(start.has_value());
  EXPECT_FALSE(start->local_frame);
  EXPECT_EQ(start->motion_source, OdometryStart::MotionSource::kFixTrack);
  EXPECT_GT(start->first_frame, 0u);  // a 2 m baseline first
  EXPECT_NEAR(start->motion_per_sweep.translation().norm(), 0.3, 1e-6);
  EXPECT_NEAR(start->motion_per_sweep.translation().x(), 0.3, 1e-6);  // forward in the sensor frame
  ASSERT_TRUE(start->motion_sigma.has_value());
  EXPECT_LT((*start->motion_sigma)[0], 0.05);
}

TEST(pipeline_odometry_start, WithoutFixTheSpeedOverGroundGivesTheMotion) {
  const auto gnss = epochs(nmea::SolutionKind::kSingle, true);
  EXPECT_FALSE(findOdometryStart(sweeps(), 0, gnss, {}, false).has_value());  // GNSS/SLAM needs a FIX baseline
  const auto start = findOdometryStart(sweeps(), 0, gnss, {}, true);
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(start->local_frame);
  EXPECT_EQ(start->first_frame, 0u);
  EXPECT_EQ(start->motion_source, OdometryStart::MotionSource::kSpeedOverGround);
  // A local frame knows no heading: the step goes along the bow, the crab left to the sigma across it.
  EXPECT_NEAR(start->motion_per_sweep.translation().x(), 0.3, 1e-6);
  EXPECT_NEAR(start->motion_per_sweep.translation().y(), 0.0, 1e-9);
  ASSERT_TRUE(start->motion_sigma.has_value());
  EXPECT_LT((*start->motion_sigma)[0], 0.02);
  EXPECT_GT((*start->motion_sigma)[1], 0.02);
}

TEST(pipeline_odometry_start, NothingMeansUnknownNotZero) {
  const auto start = findOdometryStart(sweeps(), 3, {}, {}, true);
  ASSERT_TRUE(start.has_value());
  EXPECT_TRUE(start->local_frame);
  EXPECT_EQ(start->first_frame, 3u);
  EXPECT_EQ(start->motion_source, OdometryStart::MotionSource::kUnknown);
  EXPECT_FALSE(start->motion_sigma.has_value());
  EXPECT_FALSE(findOdometryStart(sweeps(), 0, {}, {}, false).has_value());
}

}  // namespace
}  // namespace rivermap::pipeline
