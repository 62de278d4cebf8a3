#pragma once
// Which scan points a relocalization matches: finite points within range; of those, the ones whose map
// height at the prior lies in the map's height band (widened by a margin: the map holds nothing else);
// their x/y in the levelled sensor frame (the prior's roll and pitch removed) for the coarse search; and
// one point per fine voxel, subsampled to a budget, for the ICP.
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace rivermap::relocalization {

struct ScanSelectionConfig {
  double min_range_m = 1.0;
  double max_range_m = 120.0;
  double band_margin_m = 0.25;         ///< the map's band widened by this, below and above
  double fine_voxel_m = 0.3;           ///< one fine-stage point per voxel (sensor frame)
  std::size_t max_fine_points = 2000;  ///< deterministic uniform subsample beyond
};

struct ScanSelectionCounts {
  std::size_t input = 0, invalid = 0, out_of_range = 0, valid = 0, band = 0, fine = 0;
  double max_range_m = 0.0;  ///< of the valid points
};

class ScanSelector {
 public:
  explicit ScanSelector(const ScanSelectionConfig& config) : config_(config) {}

  /// Fills valid(), band(), levelXy() and fine(); buffers are reused across calls.
  ScanSelectionCounts select(const std::vector<Eigen::Vector3d>& scan_sensor, const Eigen::Isometry3d& T_map_sensor_prior,
                             double band_min_z_m, double band_max_z_m);

  const std::vector<Eigen::Vector3d>& valid() const { return valid_; }
  const std::vector<Eigen::Vector3d>& band() const { return band_; }
  const std::vector<Eigen::Vector2d>& levelXy() const { return level_xy_; }  ///< band points, levelled frame
  const std::vector<Eigen::Vector3d>& fine() const { return fine_; }
  const ScanSelectionConfig& config() const { return config_; }

 private:
  void sortForLocality(std::vector<Eigen::Vector3d>& points);

  ScanSelectionConfig config_;
  std::vector<Eigen::Vector3d> valid_, band_, fine_, sorted_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> morton_;
  std::vector<Eigen::Vector2d> level_xy_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> order_;
};

/// The levelling rotation of a prior: Rz(-yaw) R, which keeps roll and pitch and removes the yaw.
Eigen::Matrix3d levellingOf(const Eigen::Matrix3d& R_map_sensor);
double yawOf(const Eigen::Matrix3d& R_map_sensor);

}  // namespace rivermap::relocalization
