#include "client/replay/looped_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "client/replay/nmea_time_shift.hpp"
#include "client/replay/packet_stamp.hpp"
#include "shared/velodyne/velodyne_packet.hpp"

namespace rivermap::replay {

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
      moveStamp(message.data, message.size, kDataStampByte, shift_s);
      break;
    case MessageKind::kLidarPosition:
      if (auto position = velodyne::parsePositionPacket(message.data, message.size)) {
        position->stamp_us_past_hour = jumpedStamp_us(position->stamp_us_past_hour, shift_s);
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
