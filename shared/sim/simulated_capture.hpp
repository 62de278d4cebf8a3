#pragma once
// A simulated Velodyne on the wire: the firings of consecutive sweeps (LidarModel::scanFirings) become the
// sensor's data packets in a pcap capture, as a VLP-16, VLP-32C or HDL-32E sends them: 12 blocks per packet, a
// block holding one firing sequence of 32 lasers (two of 16 for the VLP-16), its azimuth the rotor's at the
// sequence's start, the packet stamped with the microseconds past the UTC hour of its first firing (the sensor
// is PPS-locked to the GNSS receiver) and captured when its last firing is done. After every 14 data packets a
// position packet echoes the last $GPRMC the receiver sent, with PPS locked (the manuals' ratio).
#include <cstdint>
#include <filesystem>
#include <string>

#include "shared/sim/lidar_model.hpp"
#include "shared/velodyne/pcap_writer.hpp"
#include "shared/velodyne/velodyne_model.hpp"
#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::sim {

class SimulatedCapture {
 public:
  /// `steps_per_sweep` and `sweep_duration_s` as the model renders; throws InputError for an unknown model.
  SimulatedCapture(const std::filesystem::path& pcap, const LidarConfig& config, std::size_t steps_per_sweep,
                   velodyne::UdpEndpoints data, velodyne::UdpEndpoints position);

  /// Appends the next sweep (in time order, the one after the last); returns the byte offset of the record
  /// that holds its first firing, for the frame index.
  std::uint64_t addSweep(double stamp_s, const SweepFirings& firings);
  /// The $GPRMC sentence (without CR LF) the sensor echoes from now on.
  void setRmc(std::string sentence) { rmc_ = std::move(sentence); }
  /// Completes the last packet (the rest of its blocks fire into nothing) and closes the file.
  void commit();
  std::uint64_t dataPackets() const { return data_packets_; }

 private:
  void addSequence(double stamp_s, std::uint16_t azimuth, const float* range_m, const std::uint8_t* intensity);
  void flushPacket();

  velodyne::PcapWriter writer_;
  velodyne::VelodyneModel model_;
  double distance_resolution_m_;
  double step_s_;  ///< between firing sequences
  int sequences_per_block_;
  int azimuth_step_units_;  ///< between sequences [0.01 deg], for the padding at the end
  velodyne::UdpEndpoints data_, position_;
  velodyne::DataPacket packet_{};
  int blocks_ = 0, sequence_in_block_ = 0;
  double packet_stamp_s_ = 0.0, last_sequence_s_ = 0.0;
  std::uint16_t last_azimuth_ = 0;
  std::uint64_t data_packets_ = 0;
  std::string rmc_;
};

}  // namespace rivermap::sim
