#include "client/onboard/lidar_receiver.hpp"

#include <cmath>
#include <cstring>

#include "shared/core/clocks.hpp"

namespace rivermap::onboard {

namespace {
constexpr double kClockSettle_s = 1.0;  ///< without a position packet this long, the sensor's clock runs free
constexpr double kSilence_s = 0.1;      ///< no data packet this long (a VLP sends one every 0.6 ms): a silence
}  // namespace

LidarReceiver::LidarReceiver(const LiveLidarSettings& settings, PacketTap tap)
    : settings_(settings), tap_(std::move(tap)), udp_(settings.udp), clock_(settings.clock),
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
    if (got && tap_)
      tap_(settings_.name, packet.host_stamp_s, packet.kind == velodyne::PacketKind::kData ? udp_.dataPort() : udp_.positionPort(),
           packet.data, packet.size);
    if (got && packet.kind == velodyne::PacketKind::kPosition) {
      if (const auto position = velodyne::parsePositionPacket(packet.data, packet.size)) clock_.position(*position, packet.host_stamp_s);
      settle(host_s, on_sweep);
    } else if (got) {
      onData(packet, host_s);
    }
    if (!clock_settled_ && first_data_host_s_ >= 0.0 && host_s - first_data_host_s_ >= kClockSettle_s) settle(host_s, on_sweep);
    decodeDue(host_s, on_sweep, false);
    if (sweep_open_ && host_s - last_packet_host_s_ > kSilence_s) finishSweep(host_s, on_sweep);
    if (!got && left_s <= 0.0) return;
  }
}

void LidarReceiver::onData(const velodyne::VelodynePacket& packet, double host_s) {
  const auto header = velodyne::parseDataPacket(packet.data, packet.size);
  if (!header) return;
  ++health_.packets;
  last_packet_host_s_ = host_s;
  // The sensor's clock is PPS-locked UTC or free-running, and only its position packets (one in 14) say
  // which: until one came, or for a second, packets are held unstamped (a sweep stamped on the wrong clock
  // would be years off the GNSS epochs).
  if (!clock_settled_) {
    if (first_data_host_s_ < 0.0) first_data_host_s_ = host_s;
    unsettled_.emplace_back();
    HeldPacket& held = unsettled_.back();
    held.stamp_us = header->stamp_us_past_hour, held.received_utc_s = packet.host_stamp_s, held.received_host_s = host_s;
    std::memcpy(held.bytes.data(), packet.data, velodyne::kDataPacketSize);
    return;
  }
  // One that comes after a newer one was released is dropped; the gap it leaves counts it as lost.
  reorder_.push(packet.data, header->stamp_us_past_hour, packet.host_stamp_s, host_s);
}

// The clock is known: what came before goes through the reordering and the decoder as if it came now.
void LidarReceiver::settle(double host_s, const SweepHandler& on_sweep) {
  if (clock_settled_) return;
  clock_settled_ = true;
  for (const HeldPacket& held : unsettled_) {
    reorder_.push(held.bytes.data(), held.stamp_us, held.received_utc_s, held.received_host_s);
    decodeDue(host_s, on_sweep, false);
  }
  unsettled_.clear();
  unsettled_.shrink_to_fit();
}

// The packets stopped mid-turn: the sweep in progress is handed on as it is (the file decoder does the same
// at the end of a capture), and the next packet starts a new one.
void LidarReceiver::finishSweep(double host_s, const SweepHandler& on_sweep) {
  decodeDue(host_s, on_sweep, true);
  decoder_.finish(completed_);
  handOn(on_sweep);
  sweep_open_ = false;
}

// Gaps in the released packets' stamps: a packet every 1 / packetRate_hz, so a gap of k periods lost k - 1.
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
    countLoss(p->stamp_us, p->received_host_s);  // in firing order: a swapped pair leaves no gap
    const std::size_t jumps_before = clock_.jumps();
    decoder_.addPacket(p->bytes.data(), p->bytes.size(), clock_.stamp_s(p->stamp_us, p->received_utc_s), completed_);
    if (clock_.jumps() != jumps_before) health_.last_clock_jump_host_s = host_s;
    sweep_open_ = true;
    handOn(on_sweep);
    previous_received_host_s_ = p->received_host_s;
  }
}

// Every sweep the decoder completes from the stream's first cut on, the one cut short by a silence included
// (the file decoder makes the same ones), unless the clock tore it. The turn in progress when a stream
// starts (power-on, the end of a silence) is not: a recorded pass never starts mid-turn either. A sweep's
// last packet is the one before the one that crossed the cut (the last one, at a silence): latency counts
// from there.
void LidarReceiver::handOn(const SweepHandler& on_sweep) {
  for (auto& sweep : completed_) {
    if (!sweep.starts_at_cut || !usable(sweep)) continue;
    ++health_.sweeps;
    health_.last_sweep_host_s = previous_received_host_s_;
    on_sweep(LidarSweep{settings_.name, sweep.stamp_s, std::move(sweep.cloud), previous_received_host_s_});
  }
  completed_.clear();
}

// A sweep the clock tore (its stamps jumped inside it, before the jump was taken out), or one that does not
// follow the last: dropped and counted, never handed on (the localizer needs sweeps in time order).
bool LidarReceiver::usable(const velodyne::Sweep& sweep) {
  constexpr double kMaxSpan_s = 0.35;  // a turn takes 0.1 s at 600 rpm, 0.2 s at 300: a torn sweep spans the jump
  const double span_s = sweep.cloud.empty() ? 0.0 : static_cast<double>(sweep.cloud.back().t);
  const bool follows = last_sweep_stamp_s_ < 0.0 || (sweep.stamp_s > last_sweep_stamp_s_ && sweep.stamp_s < last_sweep_stamp_s_ + 1.0);
  if (span_s > kMaxSpan_s || span_s < 0.0 || !follows) {
    ++health_.sweeps_torn;
    if (last_sweep_stamp_s_ < 0.0 || sweep.stamp_s > last_sweep_stamp_s_ + 1.0) last_sweep_stamp_s_ = -1.0;  // a new timeline
    return false;
  }
  last_sweep_stamp_s_ = sweep.stamp_s;
  return true;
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
