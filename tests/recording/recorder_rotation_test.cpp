// Rotation: a new file every rotate_after_s of stream time or before rotate_after_bytes, named after its stream
// and UTC start; every file reads back through PcapReader with the datagrams sent, or as the NMEA lines sent;
// a file appears under its final name only when it is complete.
#include <gtest/gtest.h>

#include <cmath>

#include "client/recording/recorder.hpp"
#include "client/recording/recording_name.hpp"
#include "tests/recording/recording_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::recording {
namespace {

using namespace test;

class recording_rotation : public rivermap::test::TempDirTest {
 protected:
  RecorderSettings settings() const {
    RecorderSettings settings;
    settings.folder = path("rec");
    return settings;
  }
};

TEST_F(recording_rotation, ByStreamTimeEveryFileHoldsItsDatagrams) {
  RecorderSettings s = settings();
  s.rotate_after_s = 9.995;  // packets every 10 ms: the 1000th after a file's first starts the next file
  std::vector<Datagram> sent;
  {
    Recorder recorder(s);
    // Stamps between whole microseconds, as a host clock gives them; pcap keeps microseconds.
    for (int i = 0; i < 3500; ++i) sent.push_back(packet(i, kStart_s + 0.25 + 0.01 * i + 4e-7));
    for (const Datagram& d : sent) add(recorder, "vlp32c", d);
    recorder.close();
    const StreamStats stats = streamNamed(recorder.stats(), "vlp32c");
    EXPECT_EQ(stats.records, 3500u);
    EXPECT_EQ(stats.files_closed, 4u);
    EXPECT_EQ(stats.bytes, folderBytes(s.folder));
    EXPECT_FALSE(stats.stopped);
  }
  const std::vector<std::string> expected = {"vlp32c-20240402T010000Z.pcap", "vlp32c-20240402T010010Z.pcap",
                                             "vlp32c-20240402T010020Z.pcap", "vlp32c-20240402T010030Z.pcap"};
  ASSERT_EQ(fileNames(s.folder), expected);
  for (std::size_t f = 0; f < expected.size(); ++f) {
    const auto first = sent.begin() + static_cast<std::ptrdiff_t>(1000 * f);
    const auto last = f + 1 < expected.size() ? first + 1000 : sent.end();
    SCOPED_TRACE(expected[f]);
    expectSameDatagrams(readPcap(s.folder / expected[f]), std::vector<Datagram>(first, last));
  }
}

TEST_F(recording_rotation, BySizeNoFileGrowsPastTheLimit) {
  RecorderSettings s = settings();
  s.rotate_after_bytes = kPcapHeaderBytes + 10 * kDataRecordBytes;  // exactly ten data packets
  std::vector<Datagram> sent;
  Recorder recorder(s);
  for (int i = 0; i < 35; ++i) sent.push_back(packet(i, kStart_s + 0.001 * i, false));  // all in one second
  for (const Datagram& d : sent) add(recorder, "vlp16", d);
  recorder.close();
  // Files that start within the same second get a sequence number, in the order they were written.
  const std::vector<std::string> expected = {"vlp16-20240402T010000Z-1.pcap", "vlp16-20240402T010000Z-2.pcap",
                                             "vlp16-20240402T010000Z-3.pcap", "vlp16-20240402T010000Z.pcap"};
  ASSERT_EQ(fileNames(s.folder), expected);
  const std::vector<std::string> in_order = {expected[3], expected[0], expected[1], expected[2]};
  for (std::size_t f = 0; f < in_order.size(); ++f) {
    const std::uint64_t records = f < 3 ? 10 : 5;
    EXPECT_EQ(fs::file_size(s.folder / in_order[f]), kPcapHeaderBytes + records * kDataRecordBytes) << f;
    const auto first = sent.begin() + static_cast<std::ptrdiff_t>(10 * f);
    expectSameDatagrams(readPcap(s.folder / in_order[f]),
                        std::vector<Datagram>(first, first + static_cast<std::ptrdiff_t>(records)));
  }
  EXPECT_EQ(streamNamed(recorder.stats(), "vlp16").files_closed, 4u);
}

TEST_F(recording_rotation, NmeaLinesKeepTheirEndingsAndRotateByTimeAndSize) {
  RecorderSettings s = settings();
  s.rotate_after_s = 1.0;
  s.rotate_after_bytes = 100;
  const std::vector<std::string> lines = {"$GPRMC,010000.00,A*00\r\n", "$GPGGA,010000.00*00\n", "$GPGSA,1*00",
                                          "$GPRMC,010001.00,A*00\r\n", std::string(150, 'x') + "\r\n", "$GPZDA*00\r\n"};
  const std::vector<double> stamps_s = {0.2, 0.4, 0.6, 1.25, 1.3, 1.4};  // the 5th is bigger than a whole file
  Recorder recorder(s);
  for (std::size_t i = 0; i < lines.size(); ++i) recorder.addNmea("gnss", kStart_s + stamps_s[i], lines[i]);
  recorder.close();
  const std::vector<std::string> expected = {"gnss-20240402T010000Z.nmea", "gnss-20240402T010001Z-1.nmea",
                                             "gnss-20240402T010001Z-2.nmea", "gnss-20240402T010001Z.nmea"};
  ASSERT_EQ(fileNames(s.folder), expected);
  EXPECT_EQ(readText(s.folder / expected[0]), lines[0] + lines[1] + lines[2] + "\n");  // a line ending added
  EXPECT_EQ(readText(s.folder / expected[3]), lines[3]);
  EXPECT_EQ(readText(s.folder / expected[1]), lines[4]);
  EXPECT_EQ(readText(s.folder / expected[2]), lines[5]);
  const StreamStats stats = streamNamed(recorder.stats(), "gnss");
  EXPECT_EQ(stats.kind, StreamKind::kNmea);
  EXPECT_EQ(stats.records, 6u);
  EXPECT_EQ(stats.bytes, folderBytes(s.folder));
}

TEST_F(recording_rotation, AnOpenFileNeverAppearsUnderItsFinalName) {
  RecorderSettings s = settings();
  s.rotate_after_s = 10.0;
  Recorder recorder(s);
  add(recorder, "vlp32c", packet(0, kStart_s));
  recorder.addNmea("gnss", kStart_s, "$GPRMC*00\r\n");
  const RecorderStats open = recorder.stats();
  ASSERT_EQ(open.streams.size(), 2u);
  for (const StreamStats& stream : open.streams) {
    EXPECT_FALSE(fs::exists(stream.open_file)) << stream.open_file;
    EXPECT_TRUE(fs::exists(temporaryPathOf(stream.open_file))) << stream.open_file;
  }
  const fs::path first = open.streams[0].open_file;
  add(recorder, "vlp32c", packet(1, kStart_s + 10.0));  // rotates: the first file is complete now
  EXPECT_TRUE(fs::exists(first));
  EXPECT_FALSE(fs::exists(temporaryPathOf(first)));
  const fs::path second = streamNamed(recorder.stats(), "vlp32c").open_file;
  EXPECT_NE(second, first);
  EXPECT_FALSE(fs::exists(second));
  EXPECT_EQ(readPcap(first).size(), 1u);
  recorder.close();
  EXPECT_EQ(fileNames(s.folder), (std::vector<std::string>{"gnss-20240402T010000Z.nmea",
                                                           "vlp32c-20240402T010000Z.pcap",
                                                           "vlp32c-20240402T010010Z.pcap"}));
  EXPECT_TRUE(streamNamed(recorder.stats(), "vlp32c").open_file.empty());
  add(recorder, "vlp32c", packet(2, kStart_s + 11.0));  // after close(), the next record starts a new file
  EXPECT_EQ(streamNamed(recorder.stats(), "vlp32c").open_file, s.folder / "vlp32c-20240402T010011Z.pcap");
}

TEST_F(recording_rotation, AHostClockSteppedBackStartsANewFile) {
  Recorder recorder(settings());
  std::vector<Datagram> sent = {packet(0, kStart_s), packet(1, kStart_s + 0.5), packet(2, kStart_s - 3600.0),
                                packet(3, kStart_s - 3599.0)};
  for (const Datagram& d : sent) add(recorder, "vlp32c", d);
  recorder.close();
  ASSERT_EQ(fileNames(settings().folder),
            (std::vector<std::string>{"vlp32c-20240402T000000Z.pcap", "vlp32c-20240402T010000Z.pcap"}));
  expectSameDatagrams(readPcap(settings().folder / "vlp32c-20240402T010000Z.pcap"), {sent[0], sent[1]});
  expectSameDatagrams(readPcap(settings().folder / "vlp32c-20240402T000000Z.pcap"), {sent[2], sent[3]});
}

}  // namespace
}  // namespace rivermap::recording
