#include "shared/nmea/receiver_stream_splitter.hpp"

#include <cstdint>

namespace rivermap::nmea {

namespace {

constexpr unsigned char kUbxSync1 = 0xB5, kUbxSync2 = 0x62;
constexpr unsigned char kRtcm3Preamble = 0xD3;
constexpr std::size_t kUbxHeaderBytes = 6, kUbxChecksumBytes = 2;
constexpr std::size_t kRtcm3HeaderBytes = 3, kRtcm3CrcBytes = 3;

/// What the bytes from a sync byte on are.
struct FrameMatch {
  enum Kind { kNoFrame, kNeedMoreBytes, kFrame } kind = kNoFrame;
  std::size_t length = 0;  ///< of the whole frame, for kFrame
};

unsigned byteAt(std::string_view bytes, std::size_t index) { return static_cast<unsigned char>(bytes[index]); }

// UBX: 8-bit Fletcher over class, id, length and payload.
bool ubxChecksumHolds(std::string_view frame) {
  unsigned a = 0, b = 0;
  for (std::size_t i = 2; i + kUbxChecksumBytes < frame.size(); ++i) {
    a = (a + byteAt(frame, i)) & 0xFF;
    b = (b + a) & 0xFF;
  }
  return a == byteAt(frame, frame.size() - 2) && b == byteAt(frame, frame.size() - 1);
}

// RTCM 3: CRC-24Q (polynomial 0x1864CFB) over header and payload, sent most significant byte first.
bool rtcm3CrcHolds(std::string_view frame) {
  std::uint32_t crc = 0;
  for (std::size_t i = 0; i + kRtcm3CrcBytes < frame.size(); ++i) {
    crc ^= static_cast<std::uint32_t>(byteAt(frame, i)) << 16;
    for (int bit = 0; bit < 8; ++bit) {
      crc <<= 1;
      if (crc & 0x1000000) crc ^= 0x1864CFB;
    }
  }
  const std::size_t end = frame.size();
  const std::uint32_t sent = byteAt(frame, end - 3) << 16 | byteAt(frame, end - 2) << 8 | byteAt(frame, end - 1);
  return (crc & 0xFFFFFF) == sent;
}

FrameMatch checkedFrame(std::string_view bytes, std::size_t length, bool (*check_holds)(std::string_view)) {
  if (bytes.size() < length) return {FrameMatch::kNeedMoreBytes};
  if (!check_holds(bytes.substr(0, length))) return {};
  return {FrameMatch::kFrame, length};
}

FrameMatch matchUbx(std::string_view bytes) {
  if (bytes.size() >= 2 && byteAt(bytes, 1) != kUbxSync2) return {};
  if (bytes.size() < kUbxHeaderBytes) return {FrameMatch::kNeedMoreBytes};
  const std::size_t payload_bytes = byteAt(bytes, 4) | byteAt(bytes, 5) << 8;
  if (payload_bytes > ReceiverStreamSplitter::kMaxUbxPayloadBytes) return {};
  return checkedFrame(bytes, kUbxHeaderBytes + payload_bytes + kUbxChecksumBytes, ubxChecksumHolds);
}

FrameMatch matchRtcm3(std::string_view bytes) {
  if (bytes.size() >= 2 && (byteAt(bytes, 1) & 0xFC) != 0) return {};  // the 6 reserved bits are zero
  if (bytes.size() < kRtcm3HeaderBytes) return {FrameMatch::kNeedMoreBytes};
  const std::size_t payload_bytes = (byteAt(bytes, 1) & 0x03) << 8 | byteAt(bytes, 2);
  return checkedFrame(bytes, kRtcm3HeaderBytes + payload_bytes + kRtcm3CrcBytes, rtcm3CrcHolds);
}

FrameMatch matchFrame(std::string_view bytes) {
  if (byteAt(bytes, 0) == kUbxSync1) return matchUbx(bytes);
  if (byteAt(bytes, 0) == kRtcm3Preamble) return matchRtcm3(bytes);
  return {};
}

}  // namespace

void ReceiverStreamSplitter::push(std::string_view bytes, std::vector<std::string>& lines) {
  unscanned_.append(bytes.data(), bytes.size());
  scan(false, lines);
}

std::optional<std::string> ReceiverStreamSplitter::finish(std::vector<std::string>& lines) {
  scan(true, lines);
  if (line_.empty()) return std::nullopt;
  std::string last = std::move(line_);
  line_.clear();
  return last;
}

void ReceiverStreamSplitter::scan(bool stream_ended, std::vector<std::string>& lines) {
  std::size_t at = 0;
  for (; at < unscanned_.size(); ++at) {
    const FrameMatch match = matchFrame(std::string_view(unscanned_).substr(at));
    if (match.kind == FrameMatch::kNeedMoreBytes && !stream_ended) break;
    if (match.kind == FrameMatch::kFrame) {
      ++binary_frames_;
      binary_bytes_ += match.length;
      at += match.length - 1;
      continue;
    }
    appendText(unscanned_[at], lines);
  }
  unscanned_.erase(0, at);
}

void ReceiverStreamSplitter::appendText(char c, std::vector<std::string>& lines) {
  if (c == '\n') {
    lines.push_back(std::move(line_));
    line_.clear();
  } else if (line_.size() <= max_line_length_) {
    line_ += c;
  }
}

}  // namespace rivermap::nmea
