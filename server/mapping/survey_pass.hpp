#pragma once
// One survey pass as map input: the pass folder, the trajectory of its LiDAR (T_map_lidar, e.g. the offline
// GNSS/SLAM one that rivermap-odometry --adjusted writes, or the pass's ground truth), and the sweeps that
// trajectory covers, each with its poses at the first and the last firing for deskewing.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "shared/core/trajectory.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/map/map_manifest.hpp"
#include "shared/registration/water_level.hpp"

namespace rivermap::mapping {

inline constexpr const char* kGroundTruthTrajectory = "ground-truth";

struct PassInput {
  std::filesystem::path folder;
  std::string trajectory;  ///< a TUM file of T_map_lidar, or "ground-truth" (the pass's own LiDAR truth)
};

/// "DIR:TRAJ" (split at the last ':'; TRAJ a TUM file or "ground-truth"). Without ':' the pass gets
/// `default_trajectory`; when that is empty too, InputError says how to give one.
PassInput parsePassSpec(const std::string& spec, const std::string& default_trajectory);

/// A sweep and the LiDAR poses over it: the sweep stamp is its first firing, a point fired t seconds later
/// was seen from the pose interpolated at stamp + t (linear position, slerp rotation).
struct SweepPoses {
  std::size_t frame = 0;  ///< index in the LiDAR's frames.csv
  double stamp_s = 0.0;
  Eigen::Isometry3d T_map_lidar_start = Eigen::Isometry3d::Identity();  ///< at stamp_s
  Eigen::Isometry3d T_map_lidar_end = Eigen::Isometry3d::Identity();    ///< at stamp_s + sweep duration
};

class SurveyPass {
 public:
  /// Opens the pass and its trajectory. `lidar` empty: the pass's first LiDAR. Throws InputError naming the
  /// folder or file: missing pass, unknown LiDAR, unreadable trajectory, or one that covers less than half of
  /// the sweeps (the wrong pass's file, or a run cut short).
  static SurveyPass open(const PassInput& input, const std::string& lidar);

  const dataset::PassDataset& dataset() const { return dataset_; }
  const std::string& lidar() const { return lidar_; }
  double sweepDuration_s() const { return sweep_duration_s_; }
  /// The water's map z during the pass: the manifest's gauge value, checked against the level measured from
  /// the pass's own sweeps (the water plane below the LiDAR, whose height the trajectory gives) and replaced
  /// by it when they disagree (registration::chooseWaterLevel).
  double waterLevel_m() const { return registration::chooseWaterLevel(gaugeWaterLevel_m(), measured_water_).level_m; }
  double gaugeWaterLevel_m() const { return dataset_.manifest().water_level_m; }
  const std::optional<registration::WaterLevel>& measuredWaterLevel() const { return measured_water_; }
  double startStamp_s() const { return dataset_.manifest().start_stamp_s; }
  /// The sweeps the trajectory covers (start and end pose interpolated without a gap of 0.25 s or more), in time order.
  const std::vector<SweepPoses>& sweeps() const { return sweeps_; }
  std::size_t sweepCount() const { return sweep_count_; }
  /// Who, when, at which water level, with which trajectory and GNSS quality (reads the NMEA log).
  map::PassProvenance provenance() const;

 private:
  SurveyPass(dataset::PassDataset dataset, std::string lidar, std::string trajectory_name);
  dataset::PassDataset dataset_;
  std::string lidar_;
  std::string trajectory_name_;
  double sweep_duration_s_ = 0.1;
  std::size_t sweep_count_ = 0;
  std::vector<SweepPoses> sweeps_;
  std::optional<registration::WaterLevel> measured_water_;
};

}  // namespace rivermap::mapping
