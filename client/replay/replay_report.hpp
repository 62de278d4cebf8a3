#pragma once
// The end-of-replay summary: per stream what was sent, skipped, dropped, silenced, reordered, re-stamped or
// failed; the pacing (how late messages left); and what readers of the pty missed.
#include <ostream>

#include "client/replay/pty_sink.hpp"
#include "client/replay/stream_player.hpp"

namespace rivermap::replay {

/// `pty` may be null (no pty sink).
void writeReport(std::ostream& out, const PlayReport& report, double rate, const PtySink* pty);

/// The exit code of rivermap-replay for a report: 0 all sent, 2 some sends failed, 3 stopped by a signal.
int exitCodeOf(const PlayReport& report);

}  // namespace rivermap::replay
