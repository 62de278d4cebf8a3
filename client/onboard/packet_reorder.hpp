#pragma once
// UDP may deliver a Velodyne's packets out of order (and some not at all); the decoder needs them in firing
// order, or a late packet looks like the azimuth wrapping and cuts a sweep in two. A few packets are held and
// released in the order of their sensor stamps: when more than `depth` are held, or the oldest has waited
// `max_hold_s`. A packet older than one already released is too late and dropped (counted).
#include <array>
#include <cstdint>
#include <cstring>
#include <vector>

#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::onboard {

struct HeldPacket {
  std::uint32_t stamp_us = 0;  ///< the packet's microseconds past the hour
  double received_utc_s = 0.0, received_host_s = 0.0;
  std::array<std::uint8_t, velodyne::kDataPacketSize> bytes{};
};

class PacketReorder {
 public:
  explicit PacketReorder(std::size_t depth = 4, double max_hold_s = 0.003) : depth_(depth), max_hold_s_(max_hold_s) {
    held_.reserve(depth + 1);
  }

  /// Holds a copy of the packet; false (and counted) when it comes after a newer one was already released.
  bool push(const std::uint8_t* data, std::uint32_t stamp_us, double received_utc_s, double received_host_s) {
    if (released_any_ && before(stamp_us, last_released_us_)) return ++too_late_, false;
    if (!held_.empty() && before(stamp_us, held_.back().stamp_us)) ++reordered_;
    held_.emplace_back();
    HeldPacket& p = held_.back();
    p.stamp_us = stamp_us, p.received_utc_s = received_utc_s, p.received_host_s = received_host_s;
    std::memcpy(p.bytes.data(), data, velodyne::kDataPacketSize);
    return true;
  }
  /// The oldest held packet if it is due at `now_host_s` (or `flush`); nullptr otherwise. Valid until the next call.
  const HeldPacket* pop(double now_host_s, bool flush = false) {
    if (held_.empty()) return nullptr;
    std::size_t oldest = 0;
    for (std::size_t i = 1; i < held_.size(); ++i)
      if (before(held_[i].stamp_us, held_[oldest].stamp_us)) oldest = i;
    const bool due = flush || held_.size() > depth_ || now_host_s - held_[oldest].received_host_s >= max_hold_s_;
    if (!due) return nullptr;
    out_ = held_[oldest];
    held_.erase(held_.begin() + static_cast<std::ptrdiff_t>(oldest));
    last_released_us_ = out_.stamp_us;
    released_any_ = true;
    return &out_;
  }
  std::size_t reordered() const { return reordered_; }
  std::size_t tooLate() const { return too_late_; }

 private:
  /// a before b on the hour's microsecond clock (which wraps every hour).
  static bool before(std::uint32_t a, std::uint32_t b) {
    constexpr std::uint32_t kHour_us = 3600000000u;
    const std::uint32_t forward = (b + kHour_us - a) % kHour_us;
    return forward != 0 && forward < kHour_us / 2;
  }

  std::size_t depth_;
  double max_hold_s_;
  std::vector<HeldPacket> held_;
  HeldPacket out_;
  std::uint32_t last_released_us_ = 0;
  bool released_any_ = false;
  std::size_t reordered_ = 0, too_late_ = 0;
};

}  // namespace rivermap::onboard
