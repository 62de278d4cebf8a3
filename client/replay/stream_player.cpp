#include "client/replay/stream_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/replay/fault_filter.hpp"
#include "client/replay/reordering_stream.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace {

std::string number(double value) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string secondsText(double value_s) { return number(value_s) + " s"; }

std::string sinkNames(const std::vector<MessageSink*>& sinks) {
  std::string names;
  for (const auto* sink : sinks) names += (names.empty() ? "" : ", ") + sink->describe();
  return names.empty() ? "nowhere" : names;
}

}  // namespace

void validatePlaySettings(const PlaySettings& play) {
  if (!(play.rate > 0.0 && std::isfinite(play.rate)))
    throw InputError("--rate " + number(play.rate) + ": must be a finite number > 0 (times real time)");
  if (!(play.start_after_s >= 0.0 && std::isfinite(play.start_after_s)))
    throw InputError("--start-after " + secondsText(play.start_after_s) + ": must be >= 0");
  if (!(play.from_s >= 0.0 && std::isfinite(play.from_s)))
    throw InputError("--from " + secondsText(play.from_s) + ": must be >= 0");
  if (!(play.duration_s > 0.0)) throw InputError("--duration " + secondsText(play.duration_s) + ": must be > 0");
}

std::size_t PlayReport::failed() const {
  std::size_t total = 0;
  for (const auto& stream : streams) total += stream.failed;
  return total;
}

struct StreamPlayer::Lane {
  Lane(PlayedStream stream, FaultFilter filter, StreamReport initial)
      : played(std::move(stream)), faults(std::move(filter)), report(std::move(initial)) {}

  PlayedStream played;
  ReorderingStream* reordering = nullptr;  ///< inside played.stream when --reorder is on
  FaultFilter faults;
  TimedMessage pending;
  bool has_pending = false;
  double origin_s = 0.0;  ///< stream time of playback time 0
  StreamReport report;
};

StreamPlayer::StreamPlayer(std::vector<PlayedStream> streams, PlaySettings play, FaultSettings faults)
    : play_(play), pacer_(play.rate) {
  validatePlaySettings(play);
  std::vector<std::string> lidars;
  bool has_gnss = false;
  for (const auto& stream : streams) {
    if (stream.name == kGnssStreamName)
      has_gnss = true;
    else
      lidars.push_back(stream.name);
  }
  validateFaults(faults, lidars, has_gnss);
  for (std::size_t i = 0; i < streams.size(); ++i) {
    StreamReport report{streams[i].name, streams[i].source, sinkNames(streams[i].sinks)};
    FaultFilter filter(faults, streams[i].name, i);
    auto lane = std::make_unique<Lane>(std::move(streams[i]), std::move(filter), std::move(report));
    if (lane->played.name != kGnssStreamName && faults.reorder_probability > 0.0) {
      auto wrapped = std::make_unique<ReorderingStream>(std::move(lane->played.stream), faults.reorder_probability,
                                                        faults.seed, 2 * i + 1);
      lane->reordering = wrapped.get();
      lane->played.stream = std::move(wrapped);
    }
    lanes_.push_back(std::move(lane));
  }
}

StreamPlayer::~StreamPlayer() = default;

// First messages, the origin of every lane, and the skip to it.
void StreamPlayer::prime() {
  double earliest_s = std::numeric_limits<double>::infinity(), latest_s = -earliest_s;
  const Lane *first = nullptr, *last = nullptr;
  for (auto& lane : lanes_) {
    lane->has_pending = lane->played.stream->next(lane->pending);
    if (!lane->has_pending)
      throw InputError(lane->played.name + " (" + lane->played.source + "): nothing to play, no message in it");
    if (lane->pending.stamp_s < earliest_s) earliest_s = lane->pending.stamp_s, first = lane.get();
    if (lane->pending.stamp_s > latest_s) latest_s = lane->pending.stamp_s, last = lane.get();
  }
  if (!play_.align_starts && latest_s - earliest_s > play_.max_start_spread_s)
    throw InputError(last->played.name + " (" + last->played.source + ") starts " + secondsText(latest_s - earliest_s) +
                     " after " + first->played.name + " (" + first->played.source +
                     "): recordings on different clocks? --align-starts plays them from the same moment");
  for (auto& lane : lanes_) {
    lane->origin_s = (play_.align_starts ? lane->pending.stamp_s : earliest_s) + play_.from_s;
    if (play_.from_s > 0.0) skipToOrigin(*lane);
  }
}

// Counts the messages read and not played; those a seek jumps over are not read at all.
void StreamPlayer::skipToOrigin(Lane& lane) {
  if (lane.pending.stamp_s >= lane.origin_s) return;
  ++lane.report.skipped;
  lane.played.stream->seekBefore(lane.origin_s);
  while ((lane.has_pending = lane.played.stream->next(lane.pending)) && lane.pending.stamp_s < lane.origin_s)
    ++lane.report.skipped;
}

StreamPlayer::Lane* StreamPlayer::earliest() {
  Lane* best = nullptr;
  for (auto& lane : lanes_)
    if (lane->has_pending && (!best || lane->pending.stamp_s - lane->origin_s < best->pending.stamp_s - best->origin_s))
      best = lane.get();
  return best;
}

void StreamPlayer::advance(Lane& lane) { lane.has_pending = lane.played.stream->next(lane.pending); }

void StreamPlayer::deliver(Lane& lane) {
  bool delivered = true;
  for (MessageSink* sink : lane.played.sinks) delivered = sink->send(lane.pending) && delivered;
  if (delivered)
    ++lane.report.sent[indexOf(lane.pending.kind)];
  else
    ++lane.report.failed;
}

// One message of `lane`: judged, awaited and sent; false when `stop` came first.
bool StreamPlayer::step(Lane& lane, const std::atomic<bool>& stop, PlayReport& report) {
  const double playback_s = lane.pending.stamp_s - lane.origin_s;
  if (playback_s > play_.duration_s) return lane.has_pending = false, true;  // the rest is later still
  switch (lane.faults.judge(lane.pending, playback_s)) {
    case Verdict::kDropped:
      ++lane.report.dropped;
      break;
    case Verdict::kSilenced:
      ++lane.report.silenced;
      break;
    case Verdict::kSend:
      if (!pacer_.waitFor(playback_s, stop)) return false;
      deliver(lane);
      report.played_s = std::max(report.played_s, playback_s);
      break;
  }
  advance(lane);
  return true;
}

PlayReport StreamPlayer::play(const std::atomic<bool>& stop) {
  prime();
  PlayReport report;
  pacer_.start(play_.start_after_s);
  while (Lane* lane = earliest()) {
    if (!step(*lane, stop, report)) {
      report.interrupted = true;
      break;
    }
  }
  report.wall_s = std::max(0.0, pacer_.elapsed_s());
  report.lateness = pacer_.lateness();
  for (auto& lane : lanes_) {
    lane->report.clock_jumped = lane->faults.clockJumped();
    if (lane->reordering) lane->report.swapped = lane->reordering->swaps();
    report.streams.push_back(lane->report);
  }
  return report;
}

}  // namespace rivermap::replay
