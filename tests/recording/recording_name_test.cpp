// File names: the stream and the UTC start in the name, a sequence only when needed, and parsing back what the
// budget may count (recordings and their temporaries) while refusing everything else.
#include <gtest/gtest.h>
#include <unistd.h>

#include "client/recording/recording_name.hpp"

namespace rivermap::recording {
namespace {

constexpr std::int64_t kStart_s = 1712019600;  // 2024-04-02T01:00:00Z

TEST(recording_name, NamesCarryTheStreamAndTheUtcStartAndParseBack) {
  EXPECT_EQ(compactUtc(kStart_s + 3661), "20240402T020101Z");
  EXPECT_EQ(recordingFileName({"vlp32c", kStart_s, 0, "pcap", false}), "vlp32c-20240402T010000Z.pcap");
  EXPECT_EQ(recordingFileName({"gnss", kStart_s, 3, "nmea", false}), "gnss-20240402T010000Z-3.nmea");
  const auto parsed = parseRecordingName("port_lidar-2-20240402T010000Z-3.pcap");
  ASSERT_TRUE(parsed.has_value());
  EXPECT_EQ(parsed->stream, "port_lidar-2");
  EXPECT_EQ(parsed->start_utc_s, kStart_s);
  EXPECT_EQ(parsed->sequence, 3u);
  EXPECT_EQ(parsed->extension, "pcap");
  EXPECT_FALSE(parsed->temporary);
}

TEST(recording_name, TemporariesParseAsSuchAndForeignFilesDoNot) {
  const std::string final_name = "gnss-20240402T010000Z.nmea";
  const std::string temporary = temporaryPathOf(final_name).string();
  EXPECT_EQ(temporary, final_name + ".tmp-" + std::to_string(::getpid()));
  const auto parsed = parseRecordingName(temporary);
  ASSERT_TRUE(parsed.has_value());
  EXPECT_TRUE(parsed->temporary);
  EXPECT_EQ(parsed->start_utc_s, kStart_s);
  for (const char* foreign : {"notes.txt", ".recorder.lock", "gnss-20240402T010000Z.pcapng",
                              "gnss-20241302T010000Z.nmea", "gnss-20240230T010000Z.nmea", "-20240402T010000Z.pcap",
                              "gnss_20240402T010000Z.nmea", "gnss-20240402T010000Z.nmea.bak"})
    EXPECT_FALSE(parseRecordingName(foreign).has_value()) << foreign;
}

TEST(recording_name, StreamNamesAreSafeInAFileName) {
  for (const char* good : {"vlp32c", "port_lidar-2", "A"}) EXPECT_TRUE(isValidStreamName(good)) << good;
  for (const char* bad : {"", "../x", "a b", "a/b", "a.b", "ä"}) EXPECT_FALSE(isValidStreamName(bad)) << bad;
  EXPECT_TRUE(isValidStreamName(std::string(64, 'x')));
  EXPECT_FALSE(isValidStreamName(std::string(65, 'x')));
}

}  // namespace
}  // namespace rivermap::recording
