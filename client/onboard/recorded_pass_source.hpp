#pragma once
// A recorded pass folder as the boat lived it: the GNSS log's epochs and one LiDAR's sweeps (PCD or capture),
// each when it became available (an epoch at its stamp, a sweep at its last firing), paced at `rate` times
// the recording's speed (0: as fast as the runtime takes them). The boat powers on at the first sweep asked
// for (epochs from a second before it) and, given a number of sweeps, is off after the last one.
//
// Or, given a run's event log (<trajectory>.events.csv, client/onboard/event_log), exactly the sweeps and
// epochs that run handled, in its order, each epoch as that run received it and each event at that run's host
// time (offset to now): a live run replayed offline, late epochs, gaps and dropped sweeps included. Shore
// corrections are not in the log; sweep-to-pose latencies of such a replay are not its own.
#include <cstddef>
#include <filesystem>
#include <limits>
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
  std::filesystem::path event_order;  ///< a live run's events.csv: its events in its order (first/max_frames unused)
};

class RecordedPassSource : public SensorSource {
 public:
  /// Throws InputError naming the pass and the LiDAR, the unreadable GNSS log or the malformed event log.
  RecordedPassSource(const dataset::PassDataset& pass, const RecordedPassSettings& settings);

  bool next(SensorEvent& event, double timeout_s) override;
  bool finished() const override { return next_ >= schedule_.size(); }
  SensorHealth health() const override { return health_; }
  /// Sweeps of the event log that are not in the pass (another pass's, a turn cut short).
  std::size_t unmatchedEvents() const { return unmatched_events_; }

 private:
  static constexpr double kNow = std::numeric_limits<double>::quiet_NaN();  ///< not logged: the host's time now
  struct Scheduled {
    bool sweep = false;
    std::size_t index = 0;     ///< into the LiDAR's frames or fixes_
    double available_s = 0.0;  ///< recording time at which it is there (for pacing)
    double stamp_s = 0.0;      ///< a sweep's stamp: the index's, or the logged run's to the last bit
    double host_s = kNow;      ///< the logged run's host time since its first event
  };
  void scheduleByStamps();
  void scheduleFromEventLog(const std::filesystem::path& events);
  bool waitUntil(double recording_s, double timeout_s);

  const dataset::PassDataset& pass_;
  RecordedPassSettings settings_;
  std::vector<nmea::GnssFix> fixes_;  ///< the pass's log, or the event log's epochs
  std::vector<Scheduled> schedule_;
  std::size_t next_ = 0, unmatched_events_ = 0;
  double logged_host_origin_s_ = kNow;  ///< the host's time at the logged run's first event
  double sweep_duration_s_ = 0.1;
  double recording_start_s_ = 0.0, host_start_s_ = -1.0;
  SensorHealth health_;
};

}  // namespace rivermap::onboard
