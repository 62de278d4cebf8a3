#pragma once
// A receiver's raw bytes split into NMEA lines. Receivers that speak several protocols on one port write binary
// frames between their sentences: u-blox UBX (0xB5 0x62, class, id, 16-bit little-endian payload length,
// payload, 2-byte Fletcher checksum) and RTCM 3 corrections (0xD3, 6 zero bits and a 10-bit payload length,
// payload, 24-bit CRC-24Q). A frame whose check holds is skipped by its length and counted, so the '\n' and '$'
// bytes its payload may hold neither end a line nor start a sentence. Sync bytes whose frame does not check
// (noise, or a frame that lost bytes) are kept as text: trusting their length could swallow the sentence after
// them, and the sentence reader refuses noise anyway. (gpsd skips the claimed length even then.)
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rivermap::nmea {

class ReceiverStreamSplitter {
 public:
  /// UBX payloads claiming more are noise (gpsd's MAX_PACKET_LENGTH).
  static constexpr std::size_t kMaxUbxPayloadBytes = 9216;

  /// Lines are cut after max_line_length + 1 characters, so that a reader still sees them as too long.
  explicit ReceiverStreamSplitter(std::size_t max_line_length) : max_line_length_(max_line_length) {}

  /// Appends the lines that `bytes` completes, without their '\n'. A frame cut by the end of `bytes` waits for
  /// the next call.
  void push(std::string_view bytes, std::vector<std::string>& lines);
  /// Ends the stream: the bytes of a frame that never completed become text. Appends the lines they complete and
  /// returns the last line if no '\n' ended it.
  std::optional<std::string> finish(std::vector<std::string>& lines);

  std::size_t binaryFrames() const { return binary_frames_; }
  std::size_t binaryBytes() const { return binary_bytes_; }

 private:
  void scan(bool stream_ended, std::vector<std::string>& lines);
  void appendText(char c, std::vector<std::string>& lines);

  std::size_t max_line_length_;
  std::string unscanned_;  ///< bytes from a possible frame's sync on, waiting for the rest of the frame
  std::string line_;       ///< the line in progress
  std::size_t binary_frames_ = 0, binary_bytes_ = 0;
};

}  // namespace rivermap::nmea
