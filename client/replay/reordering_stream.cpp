#include "client/replay/reordering_stream.hpp"

#include <cstring>

namespace rivermap::replay {

ReorderingStream::ReorderingStream(std::unique_ptr<MessageStream> inner, double probability, std::uint64_t seed,
                                   std::uint64_t stream)
    : inner_(std::move(inner)), probability_(probability), random_(seed, stream) {}

bool ReorderingStream::pull(TimedMessage& out) {
  if (!has_lookahead_) return inner_->next(out);
  out = lookahead_;
  has_lookahead_ = false;
  return true;
}

// Copies the packet: the inner stream reuses its buffer on its next read.
void ReorderingStream::hold(const TimedMessage& message) {
  held_bytes_.assign(message.data, message.data + message.size);
  held_ = message;
  held_.data = held_bytes_.data();
}

bool ReorderingStream::next(TimedMessage& out) {
  if (holding_) {
    out = held_;
    holding_ = false;
    return true;
  }
  if (!pull(out)) return false;
  if (out.kind != MessageKind::kLidarData || !random_.chance(probability_)) return true;
  hold(out);
  TimedMessage following;
  if (!inner_->next(following)) return out = held_, true;
  if (following.kind != MessageKind::kLidarData) {  // no data packet to swap with: both in their order
    lookahead_ = following;
    has_lookahead_ = true;
    return out = held_, true;
  }
  std::swap(held_.stamp_s, following.stamp_s);
  out = following;
  holding_ = true;
  ++swaps_;
  return true;
}

// A packet held back, or read ahead, stays: it comes next, and the player skips it when it is before the jump.
void ReorderingStream::seekBefore(double stamp_s) { inner_->seekBefore(stamp_s); }

}  // namespace rivermap::replay
