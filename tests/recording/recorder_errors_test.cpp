// Errors: a folder that cannot be used, or a setting that cannot work, is refused at construction, naming it;
// after that nothing throws. A write or commit that fails stops only its stream, names the file and leaves no
// half-written file under a final name; a recorder destroyed without close() leaves complete files.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <limits>

#include "client/recording/recorder.hpp"
#include "client/recording/recording_name.hpp"
#include "tests/recording/recording_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::recording {
namespace {

using namespace test;
using rivermap::test::errorOf;

class recording_errors : public rivermap::test::TempDirTest {
 protected:
  RecorderSettings settings() const {
    RecorderSettings settings;
    settings.folder = path("rec");
    settings.rotate_after_bytes = kPcapHeaderBytes + 10 * kDataRecordBytes;  // ten data packets a file
    return settings;
  }
};

/// Files larger than `limit_bytes` cannot be written while it lives (EFBIG instead of SIGXFSZ).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t limit_bytes) : previous_handler_(std::signal(SIGXFSZ, SIG_IGN)) {
    ::getrlimit(RLIMIT_FSIZE, &previous_);
    rlimit limit = previous_;
    limit.rlim_cur = limit_bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &previous_);
    std::signal(SIGXFSZ, previous_handler_);
  }

 private:
  void (*previous_handler_)(int);
  rlimit previous_{};
};

TEST_F(recording_errors, AFolderThatCannotBeCreatedIsNamed) {
  writeText("plain_file", "not a folder");
  RecorderSettings s = settings();
  s.folder = path("plain_file") / "rec";
  const std::string error = errorOf([&] { Recorder recorder(s); });
  EXPECT_CONTAINS(error, "recording folder " + s.folder.string() + ": cannot create");
  EXPECT_EQ(error.find("(not an InputError)"), std::string::npos) << error;
}

TEST_F(recording_errors, ASecondRecorderOnTheSameFolderIsRefused) {
  Recorder first(settings());
  EXPECT_CONTAINS(errorOf([&] { Recorder second(settings()); }),
                  settings().folder.string() + ": in use by another recorder");
}

TEST_F(recording_errors, SettingsThatCannotWorkAreNamedWithTheirValue) {
  RecorderSettings s = settings();
  s.rotate_after_s = 0.0;
  EXPECT_CONTAINS(errorOf([&] { Recorder recorder(s); }), "rotate_after_s 0");
  s.rotate_after_s = std::nan("");
  EXPECT_CONTAINS(errorOf([&] { Recorder recorder(s); }), "rotate_after_s nan");
  s = settings();
  s.budget_bytes = 0;
  EXPECT_CONTAINS(errorOf([&] { Recorder recorder(s); }), "budget_bytes 0");
}

TEST_F(recording_errors, AWriteFailureStopsOnlyThatStreamAndLeavesNoHalfFile) {
  Recorder recorder(settings());
  std::vector<Datagram> sent;
  for (int i = 0; i < 25; ++i) sent.push_back(packet(i, kStart_s + 0.01 * i, false));
  for (const Datagram& d : sent) add(recorder, "vlp16", d);  // two files closed, a third open with five packets
  const fs::path failing = streamNamed(recorder.stats(), "vlp16").open_file;
  {
    FileSizeLimit limit(8000);  // the third file cannot grow past 8000 bytes: as a full disk would
    for (int i = 25; i < 40; ++i) add(recorder, "vlp16", packet(i, kStart_s + 0.01 * i, false));
    recorder.addNmea("gnss", kStart_s, "$GPRMC*00\r\n");  // a small file: still fine
  }
  const StreamStats lidar = streamNamed(recorder.stats(), "vlp16");
  EXPECT_TRUE(lidar.stopped);
  EXPECT_CONTAINS(lidar.error, failing.string() + ": write failed");
  EXPECT_EQ(lidar.discarded_files, 1u);
  EXPECT_GE(lidar.discarded_records, 5u);
  EXPECT_EQ(lidar.records + lidar.dropped_stopped, 40u);
  add(recorder, "vlp16", packet(40, kStart_s + 100.0, false));  // stays stopped
  EXPECT_EQ(streamNamed(recorder.stats(), "vlp16").dropped_stopped, lidar.dropped_stopped + 1);
  recorder.close();
  EXPECT_EQ(recorder.stats().errors, 1u);
  EXPECT_FALSE(fs::exists(failing));
  EXPECT_FALSE(fs::exists(temporaryPathOf(failing)));
  const std::vector<std::string> names = fileNames(settings().folder);
  ASSERT_EQ(names.size(), 3u);  // the two complete LiDAR files and the NMEA one
  EXPECT_EQ(readText(settings().folder / names[0]), "$GPRMC*00\r\n");
  const auto first = sent.begin();
  expectSameDatagrams(readPcap(settings().folder / names[2]), std::vector<Datagram>(first, first + 10));
  expectSameDatagrams(readPcap(settings().folder / names[1]), std::vector<Datagram>(first + 10, first + 20));
  EXPECT_FALSE(streamNamed(recorder.stats(), "gnss").stopped);
}

TEST_F(recording_errors, ACommitThatFailsNamesTheFileAndLeavesNothingHalfWritten) {
  Recorder recorder(settings());
  add(recorder, "vlp16", packet(0, kStart_s));
  recorder.addNmea("gnss", kStart_s, "$GPRMC*00\r\n");
  const fs::path blocked = streamNamed(recorder.stats(), "vlp16").open_file;
  fs::create_directory(blocked);  // the rename into place must fail
  recorder.close();
  const StreamStats lidar = streamNamed(recorder.stats(), "vlp16");
  EXPECT_TRUE(lidar.stopped);
  EXPECT_CONTAINS(lidar.error, blocked.string() + ": cannot rename into place");
  EXPECT_FALSE(fs::exists(temporaryPathOf(blocked)));
  EXPECT_TRUE(fs::is_directory(blocked));
  EXPECT_EQ(recorder.stats().budget.used_bytes, fs::file_size(settings().folder / "gnss-20240402T010000Z.nmea"));
  EXPECT_EQ(fileNames(settings().folder), std::vector<std::string>{"gnss-20240402T010000Z.nmea"});
}

TEST_F(recording_errors, ABadStreamNameStopsOnlyThatStream) {
  Recorder recorder(settings());
  const std::uint8_t byte = 1;
  recorder.addLidarPacket("../outside", kStart_s, {}, &byte, 1);
  recorder.addLidarPacket("../outside", kStart_s + 1.0, {}, &byte, 1);
  add(recorder, "vlp16", packet(0, kStart_s));
  const StreamStats bad = streamNamed(recorder.stats(), "../outside");
  EXPECT_TRUE(bad.stopped);
  EXPECT_CONTAINS(bad.error, "stream name '../outside'");
  EXPECT_EQ(bad.dropped_stopped, 2u);
  EXPECT_FALSE(streamNamed(recorder.stats(), "vlp16").stopped);
  recorder.close();
  EXPECT_EQ(fileNames(settings().folder), std::vector<std::string>{"vlp16-20240402T010000Z.pcap"});
  EXPECT_EQ(std::distance(fs::directory_iterator(path("")), fs::directory_iterator()), 1);  // only rec/
}

TEST_F(recording_errors, RecordsThatCannotBeWrittenAreRejectedAndTheStreamGoesOn) {
  Recorder recorder(settings());
  const std::vector<std::uint8_t> huge(70000, 0);
  recorder.addLidarPacket("vlp16", kStart_s, {}, huge.data(), huge.size());
  recorder.addLidarPacket("vlp16", std::numeric_limits<double>::quiet_NaN(), {}, huge.data(), 10);
  recorder.addLidarPacket("vlp16", -5.0, {}, huge.data(), 10);
  recorder.addNmea("gnss", kStart_s, "");
  add(recorder, "vlp16", packet(0, kStart_s));
  const StreamStats lidar = streamNamed(recorder.stats(), "vlp16");
  EXPECT_EQ(lidar.rejected, 3u);
  EXPECT_CONTAINS(lidar.rejection, "65507");
  EXPECT_EQ(lidar.records, 1u);
  EXPECT_FALSE(lidar.stopped);
  EXPECT_EQ(streamNamed(recorder.stats(), "gnss").rejected, 1u);
  EXPECT_EQ(recorder.stats().errors, 0u);
}

TEST_F(recording_errors, ARecorderDestroyedWithoutCloseLeavesCompleteFiles) {
  std::vector<Datagram> sent;
  {
    Recorder recorder(settings());
    for (int i = 0; i < 15; ++i) sent.push_back(packet(i, kStart_s + 2.0 * i, false));
    for (const Datagram& d : sent) add(recorder, "vlp16", d);
    recorder.addNmea("gnss", kStart_s, "$GPRMC*00\r\n");
  }
  EXPECT_EQ(fileNames(settings().folder),
            (std::vector<std::string>{"gnss-20240402T010000Z.nmea", "vlp16-20240402T010000Z.pcap",
                                      "vlp16-20240402T010020Z.pcap"}));
  expectSameDatagrams(readPcap(settings().folder / "vlp16-20240402T010000Z.pcap"),
                      std::vector<Datagram>(sent.begin(), sent.begin() + 10));
  expectSameDatagrams(readPcap(settings().folder / "vlp16-20240402T010020Z.pcap"),
                      std::vector<Datagram>(sent.begin() + 10, sent.end()));
  EXPECT_EQ(readText(settings().folder / "gnss-20240402T010000Z.nmea"), "$GPRMC*00\r\n");
}

}  // namespace
}  // namespace rivermap::recording
