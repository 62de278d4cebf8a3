// NMEA 0183 logs as receivers write them, and worse: every line through the sentence splitter, the checksum
// check and the epoch parser; then the same bytes as a raw receiver stream (feedBytes: UBX / RTCM 3 framing).
#include <cstdint>
#include <string_view>
#include <vector>

#include "shared/nmea/nmea_log.hpp"
#include "shared/nmea/nmea_sentence.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rivermap::nmea::NmeaParser parser;
  std::vector<rivermap::nmea::GnssFix> fixes;
  for (std::size_t begin = 0; begin <= text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    const std::string_view line = text.substr(begin, end - begin);
    (void)rivermap::nmea::hasValidChecksum(rivermap::nmea::trimLineEnd(line));
    (void)rivermap::nmea::splitSentence(rivermap::nmea::trimLineEnd(line));
    parser.feed(line, fixes);
    begin = end + 1;
  }
  parser.finish(fixes);
  // The same bytes as a receiver's raw stream (binary frames between the sentences), cut into uneven reads.
  rivermap::nmea::NmeaParser stream;
  const std::size_t read_size = size == 0 ? 1 : 1 + data[0] % 61;
  for (std::size_t begin = 0; begin < text.size(); begin += read_size)
    stream.feedBytes(text.substr(begin, read_size), fixes);
  stream.finish(fixes);
  return 0;
}
