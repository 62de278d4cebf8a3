#pragma once
// Live sensors: each LiDAR on a thread of its own (lidar_receiver), the GNSS on another (gnss_receiver), all
// into one bounded queue the runtime takes from. Sweeps are never queued without bound: when the runtime
// falls behind, a LiDAR's oldest waiting sweep is dropped and counted (a pose late by a sweep is worth less
// than the next one). GNSS epochs are small and all kept (up to a bound). The threads stop with the source.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "client/onboard/gnss_receiver.hpp"
#include "client/onboard/lidar_receiver.hpp"
#include "client/onboard/sensor_source.hpp"

namespace rivermap::onboard {

/// Every GNSS epoch as received, for recording (called on the GNSS thread).
using EpochTap = std::function<void(const nmea::GnssFix& fix)>;

struct LiveSettings {
  std::vector<LiveLidarSettings> lidars;
  LiveGnssSettings gnss;
  std::size_t max_waiting_sweeps = 1;   ///< per LiDAR; older ones are dropped
  std::size_t max_waiting_epochs = 64;
  PacketTap packet_tap;  ///< optional: every LiDAR datagram (recording in service)
  EpochTap epoch_tap;    ///< optional: every GNSS epoch
};

class LiveSensorSource : public SensorSource {
 public:
  /// Binds every LiDAR's sockets (std::runtime_error naming the port) and starts the threads.
  LiveSensorSource(const LiveSettings& settings, sensors::LinkEventHandler on_event = {});
  ~LiveSensorSource() override;

  bool next(SensorEvent& event, double timeout_s) override;
  bool finished() const override { return false; }
  SensorHealth health() const override;
  /// The ports each LiDAR bound (data, position), in the settings' order (0 in the settings: ephemeral).
  std::vector<std::pair<std::uint16_t, std::uint16_t>> boundPorts() const;

 private:
  void lidarLoop(std::size_t index);
  void gnssLoop();
  void pushSweep(std::size_t index, LidarSweep&& sweep);

  LiveSettings settings_;
  std::vector<std::unique_ptr<LidarReceiver>> receivers_;
  std::unique_ptr<GnssReceiver> gnss_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<SensorEvent> queue_;
  std::vector<std::size_t> waiting_sweeps_, dropped_;  ///< per LiDAR
  std::vector<LidarHealth> lidar_health_;               ///< copied from the receivers by their threads
  GnssHealth gnss_health_;
  std::vector<std::thread> threads_;
};

}  // namespace rivermap::onboard
