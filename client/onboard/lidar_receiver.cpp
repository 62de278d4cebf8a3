#include "client/onboard/lidar_receiver.hpp"

#include <cmath>

#include "shared/core/clocks.hpp"

namespace rivermap::onboard {

LidarReceiver::LidarReceiver(const LiveLidarSettings& settings)
    : settings_(settings), udp_(settings.udp), clock_(settings.clock),
      decoder_(settings.model, settings.calibration, settings.decoder),
      packet_period_us_(1e6 / velodyne::packetRate_hz(settings.model, false)) {
  health_.lidar = settings.name;
}

void LidarReceiver::poll(double timeout_s, const SweepHandler& on_sweep) {
  velodyne::VelodynePacket packet;
  const double until_s = steadySeconds() + timeout_s;
  for (;;) {
    const double left_s = until_s - steadySeconds();
    const bool got = udp_.next(packet, std::max(0.0, std::min(left_s, 0.002)));
    const double host_s = steadySeconds();
    if (got && packet.kind == velodyne::PacketKind::kPosition) {
      if (const auto position = velodyne::parsePositionPacket(packet.data, packet.size)) clock_.position(*position, packet.host_stamp_s);
    } else if (got) {
      onData(packet, host_s);
    }
    decodeDue(host_s, on_sweep, false);
    if (!got && left_s <= 0.0) return;
  }
}

void LidarReceiver::onData(const velodyne::VelodynePacket& packet, double host_s) {
  const auto header = velodyne::parseDataPacket(packet.data, packet.size);
  if (!header) return;
  ++health_.packets;
  countLoss(header->stamp_us_past_hour, host_s);
  if (!reorder_.push(packet.data, header->stamp_us_past_hour, packet.host_stamp_s, host_s)) ++health_.packets_lost;
  last_packet_host_s_ = host_s;
}

// Gaps in the packets' stamps: a packet every 1 / packetRate_hz, so a gap of k periods lost k - 1.
void LidarReceiver::countLoss(std::uint32_t stamp_us, double host_s) {
  if (window_start_host_s_ < 0.0 || host_s - window_start_host_s_ > settings_.loss_window_s) {
    health_.recent_loss_ratio = window_packets_ + window_lost_ > 0
                                    ? static_cast<double>(window_lost_) / static_cast<double>(window_packets_ + window_lost_)
                                    : 0.0;
    window_start_host_s_ = host_s, window_packets_ = 0, window_lost_ = 0;
  }
  ++window_packets_;
  if (have_last_ && stamp_us > last_stamp_us_) {
    const double periods = (stamp_us - last_stamp_us_) / packet_period_us_;
    const auto lost = static_cast<std::size_t>(std::max(0.0, std::round(periods) - 1.0));
    if (lost < 1000) window_lost_ += lost, health_.packets_lost += lost;  // a longer gap is a silence, not loss
  }
  if (!have_last_ || stamp_us > last_stamp_us_) last_stamp_us_ = stamp_us;
  have_last_ = true;
}

void LidarReceiver::decodeDue(double host_s, const SweepHandler& on_sweep, bool flush) {
  while (const HeldPacket* p = reorder_.pop(host_s, flush)) {
    const std::size_t jumps_before = clock_.jumps();
    decoder_.addPacket(p->bytes.data(), p->bytes.size(), clock_.stamp_s(p->stamp_us, p->received_utc_s), completed_);
    if (clock_.jumps() != jumps_before) health_.last_clock_jump_host_s = host_s;
    for (auto& sweep : completed_) {
      if (!sweep.starts_at_cut) continue;  // the first, partial sweep of a stream
      ++health_.sweeps;
      // Its last packet is the one before this (which crossed the cut): latency counts from there.
      health_.last_sweep_host_s = previous_received_host_s_;
      on_sweep(LidarSweep{settings_.name, sweep.stamp_s, std::move(sweep.cloud), previous_received_host_s_});
    }
    completed_.clear();
    previous_received_host_s_ = p->received_host_s;
  }
}

LidarHealth LidarReceiver::health() const {
  LidarHealth h = health_;
  h.packets_reordered = reorder_.reordered();
  h.pps_locked = clock_.ppsLocked();
  h.clock_offset_s = clock_.offset_s();
  h.clock_jumps = clock_.jumps();
  return h;
}

}  // namespace rivermap::onboard
