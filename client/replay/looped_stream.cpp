#include "client/replay/looped_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "client/replay/nmea_time_shift.hpp"
#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::replay {
namespace {

constexpr std::int64_t kHour_us = 3600LL * 1000000LL;
constexpr std::size_t kDataStampAt = velodyne::kDataPacketSize - 6;  // then the return mode and product bytes

std::uint32_t readLe32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 | static_cast<std::uint32_t>(p[2]) << 16 |
         static_cast<std::uint32_t>(p[3]) << 24;
}
void writeLe32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t shiftedStamp_us(std::uint32_t us_past_hour, double shift_s) {
  const std::int64_t shift_us = std::llround(shift_s * 1e6) % kHour_us;
  return static_cast<std::uint32_t>(((static_cast<std::int64_t>(us_past_hour) + shift_us) % kHour_us + kHour_us) % kHour_us);
}

}  // namespace

LoopedStream::LoopedStream(Opener open, std::size_t loops, double period_s)
    : open_(std::move(open)), loops_(std::max<std::size_t>(1, loops)), period_s_(period_s), stream_(open_()) {}

bool LoopedStream::next(TimedMessage& out) {
  for (;;) {
    if (stream_->next(out)) {
      if (loop_ > 0) shift(out, static_cast<double>(loop_) * period_s_);
      return true;
    }
    if (++loop_ >= loops_) return false;
    stream_ = open_();
  }
}

void LoopedStream::seekBefore(double stamp_s) {
  if (loop_ == 0) stream_->seekBefore(stamp_s);
}

void LoopedStream::shift(TimedMessage& message, double shift_s) {
  message.stamp_s += shift_s;
  switch (message.kind) {
    case MessageKind::kLidarData:
      if (message.size == velodyne::kDataPacketSize)
        writeLe32(message.data + kDataStampAt, shiftedStamp_us(readLe32(message.data + kDataStampAt), shift_s));
      break;
    case MessageKind::kLidarPosition:
      if (auto position = velodyne::parsePositionPacket(message.data, message.size)) {
        position->stamp_us_past_hour = shiftedStamp_us(position->stamp_us_past_hour, shift_s);
        if (!position->nmea.empty()) position->nmea = shiftNmeaTime(position->nmea, shift_s);
        velodyne::encodePositionPacket(*position, message.data);
      }
      break;
    case MessageKind::kNmeaLine:
      line_ = shiftNmeaTime(std::string_view(reinterpret_cast<const char*>(message.data), message.size), shift_s);
      message.data = reinterpret_cast<std::uint8_t*>(line_.data());
      message.size = line_.size();
      break;
  }
}

double loopPeriod_s(const std::vector<LoopedStream::Opener>& opened, double gap_s) {
  double first_s = std::numeric_limits<double>::infinity(), last_s = -first_s;
  for (const auto& open : opened) {
    const auto stream = open();
    TimedMessage message;
    bool any = false;
    while (stream->next(message)) {
      if (!any) first_s = std::min(first_s, message.stamp_s), any = true;
      last_s = std::max(last_s, message.stamp_s);
    }
  }
  if (!(last_s >= first_s)) return 0.0;
  return std::ceil(last_s - first_s + gap_s);
}

}  // namespace rivermap::replay
