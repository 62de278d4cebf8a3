#pragma once
// A LiDAR stream whose packets sometimes come out of order, as across a busy switch: with probability p a data
// packet changes places with the next message when that is a data packet too. The stamps keep their order
// (the pair's first slot carries the second packet), so the pacing is unchanged.
#include <cstdint>
#include <memory>
#include <vector>

#include "client/replay/random_fraction.hpp"
#include "client/replay/timed_message.hpp"

namespace rivermap::replay {

class ReorderingStream : public MessageStream {
 public:
  ReorderingStream(std::unique_ptr<MessageStream> inner, double probability, std::uint64_t seed, std::uint64_t stream);

  bool next(TimedMessage& out) override;
  void seekBefore(double stamp_s) override;
  std::size_t swaps() const { return swaps_; }

 private:
  bool pull(TimedMessage& out);
  void hold(const TimedMessage& message);

  std::unique_ptr<MessageStream> inner_;
  double probability_;
  RandomFraction random_;
  std::vector<std::uint8_t> held_bytes_;
  TimedMessage held_;       ///< the pair's first packet, due in the second slot
  TimedMessage lookahead_;  ///< read after a packet that was not swapped after all
  bool holding_ = false, has_lookahead_ = false;
  std::size_t swaps_ = 0;
};

}  // namespace rivermap::replay
