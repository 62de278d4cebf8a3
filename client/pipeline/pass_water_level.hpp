#pragma once
// The water level of a pass measured from the boat (registration/water_level), to check the manifest's gauge
// value for the odometry's level prior; a gauge that is missing or wrong (rivermap-import writes 0 unless told)
// is replaced by the measurement:
//  - before the odometry starts, from its first sweeps at RTK FIX epochs, each searched for the water plane
//    from the mounting's up axis and height (no odometry needed): what checks the gauge for the level prior;
//  - after the run, from every sweep seeded by a FIX whose match found the water plane: the pass's level and
//    its change during the pass (the tide), for the report.
#include <optional>
#include <string>
#include <vector>

#include "client/positioning/gnss_observation.hpp"
#include "client/positioning/pose_track.hpp"
#include "shared/dataset/pass_dataset.hpp"
#include "shared/registration/water_level.hpp"
#include "shared/registration/water_plane.hpp"

namespace rivermap::pipeline {

struct PassOdometryResult;

/// What the run used and measured.
struct PassWaterLevel {
  double gauge_m = 0.0;                          ///< the manifest's value (or the caller's override)
  std::optional<registration::WaterLevel> start;  ///< from the first FIX sweeps; nullopt: not measured
  std::optional<registration::WaterLevel> pass;   ///< over the run's FIX sweeps; nullopt: too few
  double used_m = 0.0;  ///< what the level prior took: the gauge, unless the start's level disagrees with it
};

/// The antenna height of the FIX epoch within `tolerance_s` of `stamp_s`, if any (`gnss` in time order).
std::optional<double> fixAntennaHeightAt(const std::vector<positioning::GnssObservation>& gnss, double stamp_s,
                                         double tolerance_s);

/// Samples from the sweeps from `first` on that lie at a FIX epoch (within half a sweep), until `wanted`
/// samples or `max_sweeps` sweeps are read.
std::vector<registration::WaterLevelSample> startWaterLevelSamples(const dataset::PassDataset& pass, const std::string& lidar,
                                                                  std::size_t first,
                                                                  const std::vector<positioning::GnssObservation>& gnss,
                                                                  const positioning::Extrinsics& extrinsics,
                                                                  const registration::WaterPlaneConfig& water,
                                                                  std::size_t wanted = 150, std::size_t max_sweeps = 600);

/// Samples of a run: every sweep seeded by a FIX whose match found the water plane.
std::vector<registration::WaterLevelSample> runWaterLevelSamples(const PassOdometryResult& result, double sweep_period_s);

}  // namespace rivermap::pipeline
