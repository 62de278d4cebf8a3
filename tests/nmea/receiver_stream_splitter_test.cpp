// Splitting raw receiver bytes into lines around binary frames. The frames are written out byte by byte here
// (u-blox's CFG-PRT poll with its published checksum) or checked by nmea_receiver_quirks_test's framing.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "shared/nmea/receiver_stream_splitter.hpp"

namespace rivermap::nmea {
namespace {

const std::string kUbxPoll("\xB5\x62\x06\x00\x00\x00\x06\x18", 8);  // UBX-CFG-PRT poll, checksum 06 18

TEST(nmea_stream_splitter, SplitsLinesAtLineFeedsAndKeepsTheUnendedRest) {
  ReceiverStreamSplitter splitter(1024);
  std::vector<std::string> lines;
  splitter.push("$GPHDT,274.07,T*03\r\n$GPHD", lines);
  splitter.push("T,274.08,T*0C\r\n$GPHDT,2", lines);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "$GPHDT,274.07,T*03\r");
  EXPECT_EQ(lines[1], "$GPHDT,274.08,T*0C\r");
  EXPECT_EQ(splitter.finish(lines), std::optional<std::string>("$GPHDT,2"));
  EXPECT_EQ(splitter.finish(lines), std::nullopt);
}

TEST(nmea_stream_splitter, AFrameBetweenLinesIsSkippedAndCounted) {
  ReceiverStreamSplitter splitter(1024);
  std::vector<std::string> lines;
  splitter.push("$GPHDT,274.07,T*03\r\n" + kUbxPoll + kUbxPoll + "$GPHDT,274.08,T*0C\r\n", lines);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[1], "$GPHDT,274.08,T*0C\r");
  EXPECT_EQ(splitter.binaryFrames(), 2u);
  EXPECT_EQ(splitter.binaryBytes(), 16u);
}

TEST(nmea_stream_splitter, AFrameFedByteByByteWaitsForItsEnd) {
  ReceiverStreamSplitter splitter(1024);
  std::vector<std::string> lines;
  for (const char byte : kUbxPoll + "$GPHDT,274.07,T*03\r\n") splitter.push(std::string(1, byte), lines);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "$GPHDT,274.07,T*03\r");
  EXPECT_EQ(splitter.binaryFrames(), 1u);
}

TEST(nmea_stream_splitter, SyncBytesWithoutAFrameStayText) {
  ReceiverStreamSplitter splitter(1024);
  std::vector<std::string> lines;
  std::string wrong_checksum = kUbxPoll;
  wrong_checksum.back() = '\x19';
  splitter.push(wrong_checksum + "\n\xD3\xFF\n", lines);  // 0xFF: the RTCM 3 reserved bits are not zero
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], wrong_checksum);
  EXPECT_EQ(lines[1], "\xD3\xFF");
  EXPECT_EQ(splitter.binaryFrames(), 0u);
}

TEST(nmea_stream_splitter, ALengthOverGpsdsLimitIsNoFrame) {
  ReceiverStreamSplitter splitter(1024);
  std::vector<std::string> lines;
  splitter.push(std::string("\xB5\x62\x02\x15\xFF\xFF", 6) + "\n", lines);  // 65535 payload bytes claimed
  ASSERT_EQ(lines.size(), 1u);  // not waited for
  EXPECT_EQ(lines[0].size(), 6u);
}

TEST(nmea_stream_splitter, LongLinesAreCutJustPastTheLimit) {
  ReceiverStreamSplitter splitter(10);
  std::vector<std::string> lines;
  splitter.push(std::string(100, 'A') + "\n", lines);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].size(), 11u);
}

}  // namespace
}  // namespace rivermap::nmea
