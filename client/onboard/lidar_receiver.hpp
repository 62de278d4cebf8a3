#pragma once
// One live Velodyne: its UDP packets (client/sensors/velodyne_udp_source), put back in firing order
// (packet_reorder), stamped (lidar_clock) and decoded into sweeps at the azimuth cut (shared/velodyne). Lost
// packets are counted from the gaps in the packets' own stamps (a VLP sends one every 0.55-0.66 ms).
#include <functional>
#include <string>
#include <vector>

#include "client/onboard/lidar_clock.hpp"
#include "client/onboard/packet_reorder.hpp"
#include "client/onboard/sensor_events.hpp"
#include "client/onboard/sensor_source.hpp"
#include "client/sensors/velodyne_udp_source.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"

namespace rivermap::onboard {

struct LiveLidarSettings {
  std::string name = "vlp32c";
  velodyne::VelodyneModel model = velodyne::VelodyneModel::kVlp32c;
  velodyne::VelodyneCalibration calibration = velodyne::nominalCalibration(velodyne::VelodyneModel::kVlp32c);
  sensors::UdpSourceSettings udp;  ///< bind address and the sensor's two ports
  velodyne::DecoderSettings decoder;
  LidarClockSettings clock;
  double loss_window_s = 10.0;     ///< the recent packet loss is counted over this long
};

/// Every datagram as received (data or position), for recording: the LiDAR's name, the host's UTC receive
/// time, the destination port, the payload. Called on the receiving thread.
using PacketTap = std::function<void(const std::string& lidar, double received_utc_s, std::uint16_t port,
                                     const std::uint8_t* data, std::size_t size)>;

class LidarReceiver {
 public:
  using SweepHandler = std::function<void(LidarSweep&&)>;
  /// Binds the sockets (std::runtime_error naming the address and port when it cannot).
  explicit LidarReceiver(const LiveLidarSettings& settings, PacketTap tap = {});

  /// Receives for up to `timeout_s`; complete sweeps go to `on_sweep`.
  void poll(double timeout_s, const SweepHandler& on_sweep);
  LidarHealth health() const;
  const sensors::VelodyneUdpSource& udp() const { return udp_; }

 private:
  void onData(const velodyne::VelodynePacket& packet, double host_s);
  void settle(double host_s, const SweepHandler& on_sweep);
  void decodeDue(double host_s, const SweepHandler& on_sweep, bool flush);
  void finishSweep(double host_s, const SweepHandler& on_sweep);
  void handOn(const SweepHandler& on_sweep);
  void countLoss(std::uint32_t stamp_us, double host_s);

  LiveLidarSettings settings_;
  PacketTap tap_;
  sensors::VelodyneUdpSource udp_;
  PacketReorder reorder_;
  LidarClock clock_;
  velodyne::VelodyneDecoder decoder_;
  std::vector<velodyne::Sweep> completed_;
  double packet_period_us_;
  LidarHealth health_;
  std::uint32_t last_stamp_us_ = 0;
  bool have_last_ = false;
  double window_start_host_s_ = -1.0;
  std::size_t window_packets_ = 0, window_lost_ = 0;
  double last_packet_host_s_ = 0.0, previous_received_host_s_ = 0.0;
  bool clock_settled_ = false;  ///< a position packet said which clock the sensor runs on (or a second passed)
  std::vector<HeldPacket> unsettled_;  ///< data packets that came before that, in arrival order
  bool sweep_open_ = false;            ///< the decoder holds a sweep in progress
  double last_sweep_stamp_s_ = -1.0;
  bool usable(const velodyne::Sweep& sweep);
  double first_data_host_s_ = -1.0;
};

}  // namespace rivermap::onboard
