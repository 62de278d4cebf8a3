#pragma once
// A recorded pass folder as the boat lived it: the GNSS log's epochs and one LiDAR's sweeps (PCD or capture),
// each when it became available (an epoch at its stamp, a sweep at its last firing), paced at `rate` times
// the recording's speed (0: as fast as the runtime takes them). The boat powers on at the first sweep asked
// for (epochs from a second before it) and, given a number of sweeps, is off after the last one.
#include <cstddef>
#include <string>
#include <vector>

#include "client/onboard/sensor_source.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::onboard {

struct RecordedPassSettings {
  std::string lidar = "vlp32c";
  double rate = 1.0;              ///< 1: as recorded; 2: twice as fast; 0: no pacing
  std::size_t first_frame = 0;    ///< first sweep
  std::size_t max_frames = 0;     ///< 0: to the end
};

class RecordedPassSource : public SensorSource {
 public:
  /// Throws InputError naming the pass and the LiDAR, or the unreadable GNSS log.
  RecordedPassSource(const dataset::PassDataset& pass, const RecordedPassSettings& settings);

  bool next(SensorEvent& event, double timeout_s) override;
  bool finished() const override { return next_sweep_ >= end_sweep_ && next_fix_ >= fixes_.size(); }
  SensorHealth health() const override { return health_; }

 private:
  double availableAt(bool sweep) const;  ///< recording time at which the next sweep / epoch is there
  bool waitUntil(double recording_s, double timeout_s);

  const dataset::PassDataset& pass_;
  RecordedPassSettings settings_;
  std::vector<nmea::GnssFix> fixes_;
  std::size_t next_fix_ = 0, next_sweep_ = 0, end_sweep_ = 0;
  double sweep_duration_s_ = 0.1;
  double recording_start_s_ = 0.0, host_start_s_ = -1.0;
  SensorHealth health_;
};

}  // namespace rivermap::onboard
