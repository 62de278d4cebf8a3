#pragma once
// Data for the relocalization tests and benchmark: a height-band base map integrated from a simulated pass
// with its ground-truth poses (what `rivermap-map --trajectory ground-truth` builds, minus the transient
// removal and the files), and the downsampled scan a boat uploads for one sweep.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "client/odometry/scan_preprocessor.hpp"
#include "server/map_store/map_tile.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::test {

struct TruthBandMap {
  std::vector<Eigen::Vector3f> points;  ///< map frame, one centroid per voxel
  map_store::MapTileGeometry geometry;  ///< tile size and the absolute band
  std::size_t sweeps = 0;
};

struct TruthBandMapConfig {
  std::string lidar = "vlp32c";
  std::size_t sweep_step = 5;       ///< every n-th sweep
  double tile_size_m = 50.0;
  double band_above_water_min_m = 1.5, band_above_water_max_m = 2.5;  ///< the paper's band
  double voxel_size_m = 0.1;
  int min_returns_per_voxel = 2;    ///< drops isolated spikes
};

/// The sweep's motion during its own period from the truth (the client deskews with its odometry).
inline Eigen::Isometry3d sweepMotion(const Trajectory& truth, std::size_t i) {
  if (truth.size() < 2) return Eigen::Isometry3d::Identity();
  const std::size_t a = i + 1 < truth.size() ? i : i - 1;
  return truth[a].T_map_frame.inverse() * truth[a + 1].T_map_frame;
}

inline TruthBandMap buildTruthBandMap(const dataset::PassDataset& pass, const TruthBandMapConfig& config = {}) {
  const Trajectory truth = pass.lidarGroundTruth(config.lidar);
  const auto& frames = pass.frames(config.lidar);
  if (truth.size() != frames.size()) throw InputError(pass.folder().string() + ": ground truth and frames differ in length");
  const double water = pass.manifest().water_level_m;
  TruthBandMap map;
  map.geometry.tile_size_m = config.tile_size_m;
  map.geometry.band_min_z_m = water + config.band_above_water_min_m;
  map.geometry.band_max_z_m = water + config.band_above_water_max_m;
  odometry::PreprocessConfig preprocess;
  preprocess.max_sampled_points = 0;
  odometry::ScanPreprocessor preprocessor(preprocess);
  const double sweep_s = 1.0 / pass.manifest().lidar(config.lidar).rate_hz;
  struct Sum {
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
    int count = 0;
  };
  std::unordered_map<std::uint64_t, Sum> voxels;
  io::LidarCloud cloud;
  std::vector<Eigen::Vector3d> deskewed, sampled;
  const double inverse = 1.0 / config.voxel_size_m;
  const auto axis = [&](double v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v * inverse)) + (1 << 20)) & 0x1FFFFF; };
  for (std::size_t i = 0; i < frames.size(); i += config.sweep_step) {
    pass.loadFrame(config.lidar, i, cloud);
    preprocessor.process(cloud, sweepMotion(truth, i), sweep_s, deskewed, sampled);
    for (const auto& p : deskewed) {
      const Eigen::Vector3d q = truth[i].T_map_frame * p;
      if (q.z() < map.geometry.band_min_z_m || q.z() > map.geometry.band_max_z_m) continue;
      Sum& sum = voxels[axis(q.x()) | (axis(q.y()) << 21) | (axis(q.z()) << 42)];
      sum.xyz += q;
      ++sum.count;
    }
    ++map.sweeps;
  }
  map.points.reserve(voxels.size());
  for (const auto& [key, sum] : voxels)
    if (sum.count >= config.min_returns_per_voxel) map.points.push_back((sum.xyz / sum.count).cast<float>());
  return map;
}

/// What the boat uploads for sweep `i`: the preprocessor's voxel representatives (0.25 m by default: 2-10
/// thousand points) of the deskewed sweep, sensor frame at the sweep's stamp.
class UploadedScans {
 public:
  explicit UploadedScans(const dataset::PassDataset& pass, const std::string& lidar = "vlp32c", double voxel_m = 0.25)
      : pass_(pass), lidar_(lidar), truth_(pass.lidarGroundTruth(lidar)), preprocessor_(config(voxel_m)),
        sweep_s_(1.0 / pass.manifest().lidar(lidar).rate_hz) {}

  const Trajectory& truth() const { return truth_; }
  std::vector<Eigen::Vector3d> scan(std::size_t i) {
    pass_.loadFrame(lidar_, i, cloud_);
    preprocessor_.process(cloud_, sweepMotion(truth_, i), sweep_s_, deskewed_, sampled_);
    return preprocessor_.mapPoints();
  }

 private:
  static odometry::PreprocessConfig config(double voxel_m) {
    odometry::PreprocessConfig c;
    c.max_sampled_points = 0;
    c.map_voxel_size_m = voxel_m;
    return c;
  }
  const dataset::PassDataset& pass_;
  std::string lidar_;
  Trajectory truth_;
  odometry::ScanPreprocessor preprocessor_;
  double sweep_s_;
  io::LidarCloud cloud_;
  std::vector<Eigen::Vector3d> deskewed_, sampled_;
};

}  // namespace rivermap::test
