#include "client/replay/replay_report.hpp"

#include <cstdio>
#include <string>

namespace rivermap::replay {
namespace {

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), pattern, a, b, c, d);
  return text;
}

void writeFaults(std::ostream& out, const StreamReport& s) {
  if (s.skipped) out << ", " << s.skipped << " skipped (--from)";
  if (s.dropped) out << ", " << s.dropped << " dropped (--drop)";
  if (s.silenced) out << ", " << s.silenced << " silenced";
  if (s.swapped) out << ", " << s.swapped << " pairs swapped (--reorder)";
  if (s.clock_jumped) out << ", " << s.clock_jumped << " with the clock jumped";
  if (s.failed) out << ", " << s.failed << " FAILED to send";
}

void writeStream(std::ostream& out, const StreamReport& s) {
  const auto data = s.sent[indexOf(MessageKind::kLidarData)];
  const auto position = s.sent[indexOf(MessageKind::kLidarPosition)];
  const auto lines = s.sent[indexOf(MessageKind::kNmeaLine)];
  out << "  " << s.name << ": sent ";
  if (lines > 0 || (data == 0 && position == 0))
    out << lines << " NMEA lines";
  else
    out << data << " data + " << position << " position packets";
  out << " to " << s.sinks;
  writeFaults(out, s);
  out << "\n";
}

}  // namespace

void writeReport(std::ostream& out, const PlayReport& report, double rate, const PtySink* pty) {
  out << "rivermap-replay: " << (report.interrupted ? "stopped by a signal after " : "played ")
      << format("%.3f s of stream time in %.3f s (rate %g); ", report.played_s, report.wall_s, rate)
      << format("messages left %.3f ms late on average, %.3f ms at worst\n", report.lateness.mean_s() * 1e3,
                report.lateness.max_s * 1e3);
  for (const auto& stream : report.streams) writeStream(out, stream);
  if (pty)
    out << "  pty " << pty->slavePath().string() << ": " << pty->stats().written << " lines to a reader, "
        << pty->stats().unread << " sent while no reader had it open, " << pty->stats().overrun
        << " lost to a full buffer\n";
}

int exitCodeOf(const PlayReport& report) {
  if (report.interrupted) return 3;
  return report.failed() > 0 ? 2 : 0;
}

}  // namespace rivermap::replay
