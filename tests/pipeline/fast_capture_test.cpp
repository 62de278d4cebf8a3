// A sensor already moving at 15 m/s, recorded as a real one is: the fast scenario's pass written as Velodyne
// captures (pcap) of a VLP-32C and an HDL-32E, read back through the decoder, and the odometry run with no
// GNSS at all (conventional SLAM in a local frame, the motion found by the scans). Its travelled distance must
// agree with the receiver's RMC speed over the same time: on real captures of a car at 15 m/s the odometry
// once reported 5 cm where the car went 5 m (positioning issue).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "client/pipeline/pass_odometry.hpp"
#include "tests/support/starts_passes.hpp"

namespace rivermap::pipeline {
namespace {

namespace fs = std::filesystem;

class FastCapture {
 public:
  static const FastCapture& get() {
    static const FastCapture capture;
    return capture;
  }
  dataset::PassDataset pass;

 private:
  FastCapture() : pass(generate()) {}
  ~FastCapture() { fs::remove_all(root()); }
  static fs::path root() { return fs::temp_directory_path() / ("rivermap_fast_" + std::to_string(::getpid())); }
  static dataset::PassDataset generate() {
    return test::generateScenarioPass(root(), "fast", "fifteen", 6.0, sim::LidarFormat::kCapture);
  }
};

double travelled_m(const Trajectory& t, std::size_t sweeps) {
  double d = 0.0;
  for (std::size_t i = 1; i <= sweeps && i < t.size(); ++i)
    d += (t[i].T_map_frame.translation() - t[i - 1].T_map_frame.translation()).norm();
  return d;
}

/// The RMC speed over ground integrated over [from_s, to_s] (trapezoids between the epochs).
double rmcDistance_m(const std::vector<positioning::GnssObservation>& gnss, double from_s, double to_s) {
  double d = 0.0;
  for (std::size_t i = 1; i < gnss.size(); ++i) {
    const double a = std::max(from_s, gnss[i - 1].stamp_s), b = std::min(to_s, gnss[i].stamp_s);
    if (b <= a) continue;
    d += 0.5 * (gnss[i - 1].speed_mps + gnss[i].speed_mps) * (b - a);
  }
  return d;
}

class pipeline_fast_capture : public ::testing::TestWithParam<const char*> {};

TEST_P(pipeline_fast_capture, TheOdometryTravelsWhatTheReceiverReports) {
  const auto& pass = FastCapture::get().pass;
  const std::string lidar = GetParam();
  ASSERT_TRUE(pass.isCapture(lidar));
  PassOdometryConfig config;
  config.lidar = lidar;
  config.odometry.icp.metric = registration::IcpMetric::kPointToPlane;  // the product's settings
  config.mode = Mode::kConventional;
  config.ignore_gnss = true;
  const PassOdometryResult result = runPassOdometry(pass, config);
  ASSERT_TRUE(result.local_frame);
  ASSERT_GE(result.trajectory.size(), 55u);
  PassOdometryResult receiver;
  loadPassGnss(pass, lidar, receiver);
  ASSERT_GT(receiver.gnss.size(), 25u);
  for (std::size_t sweeps : {std::size_t{10}, result.trajectory.size() - 1}) {
    const double odometry = travelled_m(result.trajectory, sweeps);
    const double rmc = rmcDistance_m(receiver.gnss, result.trajectory.front().stamp_s, result.trajectory[sweeps].stamp_s);
    std::printf("[ fast ] %s at 15 m/s, no GNSS: %.2f m travelled in %zu sweeps, the RMC speed says %.2f m\n",
                lidar.c_str(), odometry, sweeps, rmc);
    // Measured 0.988-0.999 of the truth (VLP-32C, HDL-32E); the issue asks 5 %.
    EXPECT_NEAR(odometry / rmc, 1.0, 0.025) << sweeps << " sweeps";
  }
}

INSTANTIATE_TEST_SUITE_P(Lidars, pipeline_fast_capture, ::testing::Values("vlp32c", "hdl32e"));

}  // namespace
}  // namespace rivermap::pipeline
