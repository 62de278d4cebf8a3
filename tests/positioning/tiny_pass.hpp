#pragma once
// The tiny survey pass generated once per test program (GNSS and truth only: ~0.1 s), read back, and an
// odometry simulated from the LiDAR truth with a known drift.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/eval/evaluation.hpp"
#include "shared/io/tum_trajectory.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/sim/pass_generator.hpp"
#include "shared/sim/world_builder.hpp"
#include "shared/sim/world_json.hpp"

namespace rivermap::positioning::test {

constexpr double kDeg = M_PI / 180.0;

/// The drift of the simulated odometry: scale and yaw rate per metre, plus white noise per frame.
struct Drift {
  double scale = 0.01;                    ///< 1 % too long
  double yaw_per_m_rad = 0.05 * kDeg;     ///< 0.05 deg/m
  double noise_m = 0.002;                 ///< per frame and axis
  double noise_rad = 0.01 * kDeg;         ///< per frame, yaw
  unsigned seed = 1;
};

/// T_odom_lidar from the truth's increments, corrupted by `drift`, in an odom frame turned by 40 deg.
inline OdometryTrajectory simulateOdometry(const Trajectory& gt, const Drift& drift) {
  std::mt19937 rng(drift.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  OdometryTrajectory odo;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotZ(40 * kDeg);
  T.translation() = Eigen::Vector3d(-300.0, 120.0, 5.0);
  T = T * gt.front().T_map_frame;
  odo.push_back({gt.front().stamp_s, T});
  for (std::size_t i = 1; i < gt.size(); ++i) {
    Eigen::Isometry3d step = gt[i - 1].T_map_frame.inverse() * gt[i].T_map_frame;
    const double d = step.translation().norm();
    step.translation() = step.translation() * (1.0 + drift.scale) +
                         drift.noise_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    // The yaw error turns about the odom z (gravity), as a gyro-like drift would.
    const double yaw_error = drift.yaw_per_m_rad * d + drift.noise_rad * n01(rng);
    T.translation() += T.linear() * step.translation();
    T.linear() = rotZ(yaw_error) * T.linear() * step.linear();
    odo.push_back({gt[i].stamp_s, T});
  }
  return odo;
}

class TinyPass {
 public:
  static const TinyPass& get() {
    static const TinyPass pass;
    return pass;
  }
  dataset::PassDataset dataset() const { return dataset::PassDataset::open(folder_); }

  Trajectory gt_lidar;    ///< T_map_vlp32c at the sweep stamps
  Trajectory gt_antenna;  ///< antenna position, body orientation, at the GNSS epochs
  std::vector<SectionLabel> labels;
  std::vector<nmea::GnssFix> fixes;
  std::vector<GnssObservation> observations;
  Extrinsics extrinsics;
  geo::ProjectionSpec projection;

 private:
  TinyPass() {
    root_ = std::filesystem::temp_directory_path() / ("rivermap_positioning_" + std::to_string(::getpid()));
    std::filesystem::remove_all(root_);
    const sim::ScenarioConfig scenario = sim::loadScenario("tiny");
    const sim::World world = sim::buildWorld(scenario);
    sim::GenerateOptions options;
    options.write_lidar = false;
    std::filesystem::create_directories(root_);
    sim::writeWorldJson(root_ / "world.json", world, {"survey", "navigation"});
    folder_ = sim::generatePass(scenario, world, 0, root_, options).folder;
    const dataset::PassDataset d = dataset::PassDataset::open(folder_);
    gt_lidar = d.lidarGroundTruth("vlp32c");
    gt_antenna = io::readTum(d.resolve(d.manifest().gnss.ground_truth));
    labels = d.labels();
    fixes = nmea::readNmeaLog(d.resolve(d.manifest().gnss.log));
    projection = d.manifest().projection;
    observations = toObservations(fixes, geo::MapProjection(projection));
    extrinsics.T_body_antenna = d.manifest().gnss.T_body_antenna;
    extrinsics.T_body_lidar = d.manifest().lidar("vlp32c").T_body_sensor;
  }
  ~TinyPass() { std::filesystem::remove_all(root_); }

  std::filesystem::path root_, folder_;
};

/// Horizontal / vertical ATE of `est` against the LiDAR truth, per section group.
inline eval::AteStats ate(const Trajectory& est, eval::SectionGroup group = eval::SectionGroup::kAll) {
  const TinyPass& pass = TinyPass::get();
  const eval::EvaluationReport report = eval::evaluate(pass.gt_lidar, est, pass.labels);
  for (const auto& section : report.sections)
    if (section.group == group) return section.ate;
  return {};
}

/// The position error of `est` at the frame nearest each stamp [m], horizontal.
inline double horizontalErrorAt(const Trajectory& est, double stamp_s) {
  const Trajectory& gt = TinyPass::get().gt_lidar;
  std::size_t best = 0;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (std::abs(gt[i].stamp_s - stamp_s) < std::abs(gt[best].stamp_s - stamp_s)) best = i;
  return (est[best].T_map_frame.translation() - gt[best].T_map_frame.translation()).head<2>().norm();
}

inline double hRmse(const Trajectory& est, eval::SectionGroup group = eval::SectionGroup::kAll) {
  return ate(est, group).horizontal_m.rmse;
}

}  // namespace rivermap::positioning::test
