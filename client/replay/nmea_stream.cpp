#include "client/replay/nmea_stream.hpp"

#include <algorithm>

#include "client/replay/nmea_line_stamps.hpp"

namespace rivermap::replay {

NmeaStream::NmeaStream(const std::filesystem::path& log, double latency_s) {
  for (auto& line : readStampedNmeaLines(log))
    lines_.push_back({line.stamp_s + latency_s, std::move(line.text) + "\r\n"});
}

bool NmeaStream::next(TimedMessage& out) {
  if (next_ >= lines_.size()) return false;
  Line& line = lines_[next_++];
  out.stamp_s = line.stamp_s;
  out.kind = MessageKind::kNmeaLine;
  out.port = 0;
  out.data = reinterpret_cast<std::uint8_t*>(line.bytes.data());
  out.size = line.bytes.size();
  return true;
}

void NmeaStream::seekBefore(double stamp_s) {
  const auto first =
      std::find_if(lines_.begin(), lines_.end(), [stamp_s](const Line& line) { return line.stamp_s >= stamp_s; });
  next_ = std::max(next_, static_cast<std::size_t>(first - lines_.begin()));
}

}  // namespace rivermap::replay
