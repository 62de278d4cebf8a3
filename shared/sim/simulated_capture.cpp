#include "shared/sim/simulated_capture.hpp"

#include <algorithm>
#include <cmath>

#include "shared/core/input_error.hpp"

namespace rivermap::sim {

namespace {

constexpr int kDataPerPositionPacket = 14;

velodyne::VelodyneModel modelOf(const LidarConfig& config) {
  const auto model = velodyne::parseVelodyneModel(config.model);
  if (!model) throw InputError("lidar '" + config.name + "': unknown model '" + config.model + "'");
  return *model;
}

std::uint32_t microsPastHour(double stamp_s) {
  const double past_s = stamp_s - 3600.0 * std::floor(stamp_s / 3600.0);
  return static_cast<std::uint32_t>(std::llround(past_s * 1e6)) % 3600000000u;
}

}  // namespace

SimulatedCapture::SimulatedCapture(const std::filesystem::path& pcap, const LidarConfig& config, std::size_t steps_per_sweep,
                                   velodyne::UdpEndpoints data, velodyne::UdpEndpoints position)
    : writer_(pcap), model_(modelOf(config)), distance_resolution_m_(velodyne::defaultDistanceResolution_m(model_)),
      step_s_(1.0 / (config.rate_hz * static_cast<double>(steps_per_sweep))),
      sequences_per_block_(velodyne::sequencesPerBlock(model_)),
      azimuth_step_units_(static_cast<int>(std::lround(velodyne::kAzimuthUnits / static_cast<double>(steps_per_sweep)))),
      data_(data), position_(position) {
  packet_.return_mode = static_cast<std::uint8_t>(velodyne::ReturnMode::kStrongest);
  packet_.product_id = velodyne::productId(model_);
}

std::uint64_t SimulatedCapture::addSweep(double stamp_s, const SweepFirings& firings) {
  const std::uint64_t offset = writer_.offset();  // the record the first firing will be in
  for (std::size_t k = 0; k < firings.steps; ++k) {
    const double azimuth_deg = 360.0 * static_cast<double>(k) / static_cast<double>(firings.steps);
    const auto azimuth = static_cast<std::uint16_t>(std::lround(azimuth_deg * 100.0) % velodyne::kAzimuthUnits);
    addSequence(stamp_s + static_cast<double>(k) * step_s_, azimuth, &firings.range_m[k * firings.lasers],
                &firings.intensity[k * firings.lasers]);
  }
  return offset;
}

void SimulatedCapture::addSequence(double stamp_s, std::uint16_t azimuth, const float* range_m, const std::uint8_t* intensity) {
  if (blocks_ == 0 && sequence_in_block_ == 0) packet_stamp_s_ = stamp_s;
  velodyne::RawBlock& block = packet_.blocks[blocks_];
  const int lasers = velodyne::laserCount(model_);
  if (sequence_in_block_ == 0) {
    block.flag = velodyne::kBlockFlag;
    block.azimuth = azimuth;
  }
  for (int laser = 0; laser < lasers; ++laser) {
    const double raw = std::round(static_cast<double>(range_m[laser]) / distance_resolution_m_);
    velodyne::RawReturn& r = block.returns[sequence_in_block_ * lasers + laser];
    r.distance = static_cast<std::uint16_t>(std::clamp(raw, 0.0, 65535.0));
    r.reflectivity = intensity[laser];
  }
  last_sequence_s_ = stamp_s;
  last_azimuth_ = azimuth;
  if (++sequence_in_block_ < sequences_per_block_) return;
  sequence_in_block_ = 0;
  if (++blocks_ == velodyne::kBlocksPerPacket) flushPacket();
}

void SimulatedCapture::flushPacket() {
  packet_.stamp_us_past_hour = microsPastHour(packet_stamp_s_);
  std::uint8_t bytes[velodyne::kDataPacketSize];
  velodyne::encodeDataPacket(packet_, bytes);
  const double sent_s = last_sequence_s_ + step_s_;  // captured once its last firing is done
  writer_.write(sent_s, data_, bytes, sizeof(bytes));
  blocks_ = 0;
  sequence_in_block_ = 0;
  if (++data_packets_ % kDataPerPositionPacket == 0) {
    velodyne::PositionPacket position;
    position.stamp_us_past_hour = microsPastHour(sent_s);
    position.pps = velodyne::PpsStatus::kLocked;
    position.nmea = rmc_;
    std::uint8_t position_bytes[velodyne::kPositionPacketSize];
    velodyne::encodePositionPacket(position, position_bytes);
    writer_.write(sent_s, position_, position_bytes, sizeof(position_bytes));
  }
}

void SimulatedCapture::commit() {
  // The rest of the last packet: the rotor turns on, the lasers see nothing.
  const float none[velodyne::kChannelsPerBlock] = {};
  const std::uint8_t dark[velodyne::kChannelsPerBlock] = {};
  while (blocks_ != 0 || sequence_in_block_ != 0) {
    const auto azimuth = static_cast<std::uint16_t>((last_azimuth_ + azimuth_step_units_) % velodyne::kAzimuthUnits);
    addSequence(last_sequence_s_ + step_s_, azimuth, none, dark);
  }
  writer_.commit();
}

}  // namespace rivermap::sim
