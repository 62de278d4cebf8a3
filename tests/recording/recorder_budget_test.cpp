// The disk budget: the oldest closed files go first, across streams and across runs, never an open one; the
// folder stays within the budget at every step; what cannot fit is dropped and counted, and recording resumes
// once a file closes and can go.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <set>

#include "client/recording/recorder.hpp"
#include "client/recording/recording_name.hpp"
#include "tests/recording/recording_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::recording {
namespace {

using namespace test;

constexpr std::uint64_t kFileBytes = kPcapHeaderBytes + 10 * kDataRecordBytes;  // ten data packets a file

class recording_budget : public rivermap::test::TempDirTest {
 protected:
  RecorderSettings settings(std::uint64_t budget_bytes) const {
    RecorderSettings settings;
    settings.folder = path("rec");
    settings.budget_bytes = budget_bytes;
    settings.rotate_after_bytes = kFileBytes;
    return settings;
  }
};

TEST_F(recording_budget, TheOldestClosedFilesGoFirstAcrossStreamsAndTheFolderStaysWithinIt) {
  const RecorderSettings s = settings(5 * kFileBytes + 1000);
  Recorder recorder(s);
  std::set<fs::path> created;
  for (int i = 0; i < 100; ++i) {
    for (const char* lidar : {"port", "starboard"}) {  // a second apart: every file starts in its own second
      add(recorder, lidar, packet(i, kStart_s + 2.0 * i + (lidar[0] == 'p' ? 0.0 : 1.0), false));
      created.insert(streamNamed(recorder.stats(), lidar).open_file);
      ASSERT_LE(folderBytes(s.folder), s.budget_bytes) << i;
    }
  }
  recorder.close();
  ASSERT_EQ(created.size(), 20u);
  const RecorderStats stats = recorder.stats();
  const std::vector<std::string> kept = fileNames(s.folder);
  EXPECT_EQ(kept.size(), 5u);  // five whole files fit
  EXPECT_EQ(stats.budget.deleted_files, 15u);
  EXPECT_EQ(stats.budget.deleted_bytes, 15 * kFileBytes);
  EXPECT_EQ(stats.budget.used_bytes, folderBytes(s.folder));
  EXPECT_EQ(stats.budget.closed_files, 5u);
  EXPECT_EQ(stats.errors, 0u);
  std::int64_t newest_deleted_s = 0, oldest_kept_s = INT64_MAX;
  std::set<std::string> streams_deleted;
  for (const fs::path& file : created) {
    const auto name = parseRecordingName(file.filename().string());
    ASSERT_TRUE(name.has_value()) << file;
    if (!fs::exists(file)) {
      newest_deleted_s = std::max(newest_deleted_s, name->start_utc_s);
      streams_deleted.insert(name->stream);
    } else {
      oldest_kept_s = std::min(oldest_kept_s, name->start_utc_s);
      EXPECT_EQ(readPcap(file).size(), 10u) << file;
    }
  }
  EXPECT_LT(newest_deleted_s, oldest_kept_s);
  EXPECT_EQ(streams_deleted, (std::set<std::string>{"port", "starboard"}));
  for (const StreamStats& stream : stats.streams) EXPECT_EQ(stream.dropped_over_budget, 0u) << stream.name;
}

TEST_F(recording_budget, EarlierRunsFilesCountAndGoFirstButForeignFilesAreLeftAlone) {
  const RecorderSettings s = settings(60000);
  fs::create_directories(s.folder);
  writeText("rec/old-20200101T000000Z.pcap", std::string(30000, 'a'));
  writeText("rec/old-20200101T000100Z.pcap.tmp-99999", std::string(20000, 'b'));  // a crash's left-over
  writeText("rec/notes.txt", std::string(50000, 'c'));
  Recorder recorder(s);
  EXPECT_EQ(recorder.stats().budget.earlier_files, 2u);
  EXPECT_EQ(recorder.stats().budget.used_bytes, 50000u);
  for (int i = 0; i < 7; ++i) add(recorder, "vlp16", packet(i, kStart_s + i, false));  // 58872 bytes: fits
  EXPECT_EQ(recorder.stats().budget.deleted_files, 0u);
  add(recorder, "vlp16", packet(7, kStart_s + 7, false));  // would pass 60000: the oldest goes
  EXPECT_FALSE(fs::exists(s.folder / "old-20200101T000000Z.pcap"));
  EXPECT_TRUE(fs::exists(s.folder / "old-20200101T000100Z.pcap.tmp-99999"));
  for (int i = 8; i < 40; ++i) add(recorder, "vlp16", packet(i, kStart_s + i, false));
  recorder.close();
  const RecorderStats stats = recorder.stats();
  EXPECT_EQ(stats.budget.deleted_files, 2u);
  EXPECT_EQ(stats.budget.deleted_bytes, 50000u);
  EXPECT_EQ(readText(s.folder / "notes.txt"), std::string(50000, 'c'));
  EXPECT_EQ(stats.budget.used_bytes + 50000, folderBytes(s.folder));  // notes.txt is not the recorder's
}

TEST_F(recording_budget, WhatCannotFitIsDroppedUntilAFileClosesAndCanGo) {
  RecorderSettings s = settings(kPcapHeaderBytes + 3 * kDataRecordBytes + 100);  // three packets at most
  s.rotate_after_bytes = 1u << 30;
  s.rotate_after_s = 10.0;
  Recorder recorder(s);
  std::vector<Datagram> sent;
  for (int i = 0; i < 14; ++i) sent.push_back(packet(i, kStart_s + i, false));  // one a second
  for (const Datagram& d : sent) add(recorder, "vlp16", d);
  StreamStats stream = streamNamed(recorder.stats(), "vlp16");
  EXPECT_EQ(stream.records, 6u);              // 0..2 in the first file, 10..12 in the second
  EXPECT_EQ(stream.dropped_over_budget, 8u);  // 3..9 while the first was open, 13 in the second
  EXPECT_EQ(recorder.stats().budget.deleted_files, 1u);  // the first, closed at 10 s to make room
  EXPECT_LE(folderBytes(s.folder), s.budget_bytes);
  recorder.close();
  ASSERT_EQ(fileNames(s.folder), std::vector<std::string>{"vlp16-20240402T010010Z.pcap"});
  expectSameDatagrams(readPcap(s.folder / "vlp16-20240402T010010Z.pcap"), {sent[10], sent[11], sent[12]});
  EXPECT_FALSE(streamNamed(recorder.stats(), "vlp16").stopped);
}

}  // namespace
}  // namespace rivermap::recording
