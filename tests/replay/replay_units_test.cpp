// The parts of the replay one at a time: option values, the sensor clock jump, seeded faults, NMEA line stamps,
// the capture stream's buffer and seek, and the player's merge, window (--from, --duration), start check and
// stop, with in-memory streams and a sink that notes when each message left.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "client/replay/capture_stream.hpp"
#include "client/replay/fault_filter.hpp"
#include "client/replay/nmea_line_stamps.hpp"
#include "client/replay/replay_options.hpp"
#include "client/replay/replay_sources.hpp"
#include "client/replay/stream_player.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/nmea/nmea_sentence.hpp"
#include "tests/replay/replay_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::replay {
namespace {

using rivermap::test::errorOf;
const std::string kVelodyne = std::string(RIVERMAP_REAL_DATA_DIR) + "/velodyne/";

TEST(replay_Options, SpecsAreParsedAndBadOnesNamed) {
  const auto lidar = parseLidarFileSpec("vlp16=" + kVelodyne + "vlp16_b.pcap:2370");
  EXPECT_EQ(lidar.name, "vlp16");
  EXPECT_EQ(lidar.capture.send_ports.data, 2370);
  EXPECT_EQ(lidar.capture.send_ports.position, 8310);  // the Velodyne pairing
  EXPECT_EQ(parseLidarFileSpec("a=" + kVelodyne + "vlp16_b.pcap:3000:3001").capture.send_ports.position, 3001);
  EXPECT_CONTAINS(errorOf([] { parseLidarFileSpec("vlp16.pcap"); }), "--lidar vlp16.pcap: expected NAME=FILE");
  EXPECT_CONTAINS(errorOf([] { parseLidarFileSpec("x=/no/such.pcap:2368"); }), "no capture file /no/such.pcap");
  EXPECT_CONTAINS(errorOf([&] { parseLidarFileSpec("x=" + kVelodyne + "vlp16_b.pcap:70000"); }),
                  "'70000' is not a UDP port");
  const auto silence = parseLidarSilence("vlp16:1.5:2");
  EXPECT_EQ(silence.stream, "vlp16");
  EXPECT_EQ(silence.from_s, 1.5);
  EXPECT_EQ(silence.to_s, 2.0);
  EXPECT_CONTAINS(errorOf([] { parseLidarSilence("vlp16:1.5"); }), "--lidar-silence vlp16:1.5: expected NAME:FROM:TO");
  EXPECT_CONTAINS(errorOf([] { parseGnssSilence("1:x"); }), "--gnss-silence 1:x: 'x' is not a number");
  const auto jump = parseClockJump("vlp32c:10:-0.25");
  EXPECT_EQ(jump.lidar, "vlp32c");
  EXPECT_EQ(jump.jump_s, -0.25);
  EXPECT_CONTAINS(errorOf([] { parseHostPort("127.0.0.1", "--nmea-udp"); }),
                  "--nmea-udp 127.0.0.1: expected HOST:PORT");
  EXPECT_EQ(parseHostPort("localhost:10110", "--nmea-udp").port, 10110);
  std::vector<LidarSource> lidars{lidar};
  offsetPorts(lidars, 10);
  EXPECT_EQ(lidars[0].capture.send_ports.data, 2380);
  EXPECT_EQ(lidars[0].capture.send_ports.position, 8320);
  EXPECT_CONTAINS(errorOf([&] { offsetPorts(lidars, 60000); }),
                  "--port-offset 60000: vlp16's port 8320 would become 68320");
}

TEST(replay_Options, FaultsAndPlaySettingsAreChecked) {
  FaultSettings faults;
  faults.drop_fraction = 1.5;
  EXPECT_CONTAINS(errorOf([&] { validateFaults(faults, {"vlp16"}, false); }), "--drop 1.5");
  faults.drop_fraction = 0.0;
  faults.silences.push_back({"vlp32", 1.0, 2.0});
  EXPECT_CONTAINS(errorOf([&] { validateFaults(faults, {"vlp16"}, false); }),
                  "no LiDAR named 'vlp32' is played (LiDARs: vlp16)");
  faults.silences = {{"vlp16", 3.0, 2.0}};
  EXPECT_CONTAINS(errorOf([&] { validateFaults(faults, {"vlp16"}, false); }), "ends before it starts");
  faults.silences = {{kGnssStreamName, 1.0, 2.0}};
  EXPECT_CONTAINS(errorOf([&] { validateFaults(faults, {"vlp16"}, false); }), "--gnss-silence: no GNSS log is played");
  PlaySettings play;
  play.rate = 0.0;
  EXPECT_CONTAINS(errorOf([&] { validatePlaySettings(play); }), "--rate 0: must be a finite number > 0");
  play.rate = 1.0;
  play.duration_s = -1.0;
  EXPECT_CONTAINS(errorOf([&] { validatePlaySettings(play); }), "--duration");
}

TEST(replay_Faults, ClockJumpWrapsAtTheHour) {
  EXPECT_EQ(jumpedStamp_us(1000000u, -2.0), 3599000000u);
  EXPECT_EQ(jumpedStamp_us(3599500000u, 1.0), 500000u);
  EXPECT_EQ(jumpedStamp_us(42u, 3600.0), 42u);
  EXPECT_EQ(jumpedStamp_us(42u, 0.000001), 43u);
  EXPECT_EQ(jumpedStamp_us(0u, -7200.5), 3599500000u);
}

// Verdicts of `count` data packets 1 ms apart.
std::vector<Verdict> verdicts(const FaultSettings& faults, std::size_t count) {
  FaultFilter filter(faults, "vlp16", 0);
  std::vector<std::uint8_t> bytes(1206, 0);
  std::vector<Verdict> out;
  for (std::size_t i = 0; i < count; ++i) {
    TimedMessage message{0.0, MessageKind::kLidarData, 2368, bytes.data(), bytes.size()};
    out.push_back(filter.judge(message, static_cast<double>(i) * 1e-3));
  }
  return out;
}

TEST(replay_Faults, DropsAreSeededAndSilencesAreHalfOpen) {
  FaultSettings faults;
  faults.drop_fraction = 0.05;
  faults.seed = 11;
  const auto a = verdicts(faults, 100000), b = verdicts(faults, 100000);
  EXPECT_EQ(a, b);  // the same seed, the same drops
  const auto dropped = std::count(a.begin(), a.end(), Verdict::kDropped);
  EXPECT_NEAR(static_cast<double>(dropped), 5000.0, 4.5 * std::sqrt(100000 * 0.05 * 0.95));
  faults.seed = 12;
  EXPECT_NE(verdicts(faults, 1000), std::vector<Verdict>(a.begin(), a.begin() + 1000));
  faults.drop_fraction = 0.0;
  faults.silences.push_back({"vlp16", 0.010, 0.020});
  const auto silenced = verdicts(faults, 30);
  for (std::size_t i = 0; i < 30; ++i)
    EXPECT_EQ(silenced[i], i >= 10 && i < 20 ? Verdict::kSilenced : Verdict::kSend) << "packet at " << i << " ms";
}

class replay_NmeaLineStamps : public rivermap::test::TempDirTest {};

TEST_F(replay_NmeaLineStamps, TimeOfDayOnTheDateOfTheRmcAcrossMidnight) {
  const std::string gga1 = nmea::withChecksum("GNGGA,235959.800,3541.0,N,13946.0,E,4,13,1.0,3.7,M,36.7,M,1.0,");
  const std::string rmc1 = nmea::withChecksum("GNRMC,235959.800,A,3541.0,N,13946.0,E,5.0,261.9,120523,,,R");
  const std::string gga2 = nmea::withChecksum("GNGGA,000000.200,3541.0,N,13946.0,E,4,13,1.0,3.7,M,36.7,M,1.0,");
  const std::string gsv = nmea::withChecksum("GPGSV,1,1,01,01,40,083,46");
  const std::string log = "# gpsd comment\r\n" + gsv + "\r\n" + gga1 + "\r\n" + rmc1 + "\r\n\r\n" + gga2 +
                          "\r\n$GNGGA,000000.400,bad*00\r\n" + gsv + "\n";
  const auto lines = readStampedNmeaLines(writeText("day.nmea", log));
  ASSERT_EQ(lines.size(), 6u);
  const double day_s = 19489.0 * 86400.0;  // 2023-05-12
  EXPECT_EQ(lines[0].text, gsv);
  EXPECT_DOUBLE_EQ(lines[0].stamp_s, day_s + 86399.8);  // untimed, before the first timed line: with it
  EXPECT_DOUBLE_EQ(lines[1].stamp_s, day_s + 86399.8);  // GGA before its epoch's RMC: the RMC's date
  EXPECT_DOUBLE_EQ(lines[2].stamp_s, day_s + 86399.8);
  EXPECT_DOUBLE_EQ(lines[3].stamp_s, day_s + 86400.2);  // past midnight: the next day
  EXPECT_DOUBLE_EQ(lines[4].stamp_s, day_s + 86400.2);  // bad checksum: no time of its own
  EXPECT_EQ(lines[4].text, "$GNGGA,000000.400,bad*00");
  EXPECT_CONTAINS(errorOf([&] { readStampedNmeaLines(writeText("nodate.nmea", gga1 + "\r\n")); }),
                  "nodate.nmea: no RMC or ZDA sentence with a date");
  EXPECT_CONTAINS(errorOf([&] { readStampedNmeaLines(path("missing.nmea")); }), "missing.nmea: cannot open");
}

TEST_F(replay_NmeaLineStamps, LinesOfAPassCarryTheirEpochsStamps) {
  const auto pass = test::generateTinyPass(path("sim"), 2.0, false);
  const auto fixes = nmea::readNmeaLog(pass / "gnss" / "gnss.nmea");
  const auto lines = readStampedNmeaLines(pass / "gnss" / "gnss.nmea");
  ASSERT_EQ(lines.size(), 3 * fixes.size());  // GGA, RMC, GST per epoch
  for (std::size_t i = 0; i < lines.size(); ++i)
    EXPECT_NEAR(lines[i].stamp_s, fixes[i / 3].stamp_s, 1e-6) << lines[i].text;
}

class replay_CaptureStream : public rivermap::test::TempDirTest {};

TEST_F(replay_CaptureStream, OneBufferAndASeekThroughTheFrameIndex) {
  const auto sources = passSources(test::generateTinyPass(path("sim"), 2.0), {});
  const auto& settings = sources.lidars.at(0).capture;
  ASSERT_GT(settings.index.size(), 10u);
  CaptureStream stream(settings);
  TimedMessage message;
  ASSERT_TRUE(stream.next(message));
  const std::uint8_t* buffer = message.data;
  std::size_t packets = 1;
  while (stream.next(message)) {
    ASSERT_EQ(message.data, buffer);  // the same buffer for every packet: no allocation per packet
    ++packets;
  }
  EXPECT_EQ(packets, stream.stats().data + stream.stats().position);
  EXPECT_EQ(stream.stats().skipped, 0u);
  const double target_s = settings.index[10].stamp_s + 0.05;
  stream.seekBefore(target_s);  // at the end already: never back
  EXPECT_FALSE(stream.next(message));
  CaptureStream fresh(settings);
  ASSERT_TRUE(fresh.next(message));
  fresh.seekBefore(target_s);
  ASSERT_TRUE(fresh.next(message));
  EXPECT_LE(message.stamp_s, target_s);
  EXPECT_GT(message.stamp_s, target_s - 0.11);  // a sweep's worth before, not the start of the file
}

// Messages at given stamps (one kind), and a sink that notes when each left.
class FakeStream : public MessageStream {
 public:
  FakeStream(std::vector<double> stamps, MessageKind kind) : stamps_(std::move(stamps)), kind_(kind), bytes_(1206, 0) {}
  bool next(TimedMessage& out) override {
    if (next_ >= stamps_.size()) return false;
    out = {stamps_[next_++], kind_, 2368, bytes_.data(), bytes_.size()};
    return true;
  }

 private:
  std::vector<double> stamps_;
  std::size_t next_ = 0;
  MessageKind kind_;
  std::vector<std::uint8_t> bytes_;
};

struct NoteSink : MessageSink {
  std::vector<std::pair<double, double>> sent;  ///< stamp, monotonic time
  bool send(const TimedMessage& m) override { return sent.emplace_back(m.stamp_s, monotonicNow_s()), true; }
  std::string describe() const override { return "notes"; }
};

std::vector<PlayedStream> twoStreams(NoteSink& sink, double second_start_s = 100.0) {
  std::vector<double> a, b;
  for (int i = 0; i < 20; ++i) a.push_back(100.0 + 0.01 * i), b.push_back(second_start_s + 0.005 + 0.02 * i);
  std::vector<PlayedStream> streams;
  streams.push_back({"a", "fake a", std::make_unique<FakeStream>(a, MessageKind::kLidarData), {&sink}});
  streams.push_back({"b", "fake b", std::make_unique<FakeStream>(b, MessageKind::kLidarData), {&sink}});
  return streams;
}

TEST(replay_Player, MergesInTimeOrderWithinTheWindow) {
  NoteSink sink;
  PlaySettings play;
  play.from_s = 0.048;  // origin 100.048: no stamp falls on a window's edge
  play.duration_s = 0.1;
  StreamPlayer player(twoStreams(sink), play, {});
  std::atomic<bool> stop{false};
  const auto report = player.play(stop);
  ASSERT_FALSE(sink.sent.empty());
  for (std::size_t i = 1; i < sink.sent.size(); ++i) EXPECT_LT(sink.sent[i - 1].first, sink.sent[i].first);
  EXPECT_GE(sink.sent.front().first, 100.048);
  EXPECT_LE(sink.sent.back().first, 100.148);
  EXPECT_EQ(report.streams[0].skipped, 5u);       // a: 100.00 .. 100.04
  EXPECT_EQ(report.streams[1].skipped, 3u);       // b: 100.005, .025, .045
  EXPECT_EQ(report.streams[0].sentTotal(), 10u);  // a: 100.05 .. 100.14
  EXPECT_EQ(report.streams[1].sentTotal(), 5u);   // b: 100.065 .. 100.145
  // Each left at its stamp after the first one's on the monotonic clock: never early, and not much late.
  for (const auto& [stamp, at] : sink.sent) {
    const double due_s = stamp - sink.sent.front().first, left_s = at - sink.sent.front().second;
    EXPECT_GE(left_s, due_s - 1e-4);
    EXPECT_LT(left_s, due_s + 0.03);
  }
}

class replay_PlayerWindow : public rivermap::test::TempDirTest {};

TEST_F(replay_PlayerWindow, FromSeeksThroughTheFrameIndexAndDurationCuts) {
  const auto sources = passSources(test::generateTinyPass(path("sim"), 2.0), {});
  NoteSink sink;
  std::vector<PlayedStream> streams;
  double origin_s = 1e300;
  std::size_t in_file = 0;
  for (const auto& lidar : sources.lidars) {
    const auto packets = test::readPackets(lidar.capture);
    origin_s = std::min(origin_s, packets.front().stamp_s);
    in_file += packets.size();
    streams.push_back({lidar.name, "capture", std::make_unique<CaptureStream>(lidar.capture), {&sink}});
  }
  PlaySettings play;
  play.rate = 4.0;
  play.from_s = 1.0;
  play.duration_s = 0.5;
  StreamPlayer player(std::move(streams), play, {});
  std::atomic<bool> stop{false};
  const auto report = player.play(stop);
  ASSERT_GT(sink.sent.size(), 1000u);
  EXPECT_GE(sink.sent.front().first, origin_s + 1.0);
  EXPECT_LE(sink.sent.back().first, origin_s + 1.5);
  const std::size_t skipped = report.streams[0].skipped + report.streams[1].skipped;
  std::printf("[ --from 1 --duration 0.5 ] %zu of %zu packets played, %zu read and skipped after the seek\n",
              sink.sent.size(), in_file, skipped);
  EXPECT_LT(skipped, in_file / 15);  // a sweep's worth before each seek point, not the whole first second
}

TEST(replay_Player, StreamsOnDifferentClocksNeedAlignStarts) {
  NoteSink sink;
  std::atomic<bool> stop{false};
  StreamPlayer apart(twoStreams(sink, 1e6), {}, {});
  EXPECT_CONTAINS(errorOf([&] { apart.play(stop); }), "b (fake b) starts 999900 s after a (fake a)");
  EXPECT_CONTAINS(errorOf([&] { apart.play(stop); }), "--align-starts");
  PlaySettings play;
  play.align_starts = true;
  StreamPlayer aligned(twoStreams(sink, 1e6), play, {});
  const auto report = aligned.play(stop);
  EXPECT_EQ(report.streams[0].sentTotal() + report.streams[1].sentTotal(), 40u);
  EXPECT_LT(report.wall_s, 0.5);  // both from playback time 0: 0.4 s of stream, not 11 days
}

TEST(replay_Player, StopEndsALongWaitAtOnce) {
  NoteSink sink;
  std::vector<PlayedStream> streams;
  streams.push_back(
      {"a", "fake", std::make_unique<FakeStream>(std::vector<double>{0.0, 30.0}, MessageKind::kLidarData), {&sink}});
  StreamPlayer player(std::move(streams), {}, {});
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop.store(true);
  });
  const double started_s = monotonicNow_s();
  const auto report = player.play(stop);
  stopper.join();
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(sink.sent.size(), 1u);
  EXPECT_LT(monotonicNow_s() - started_s, 0.2 + Pacer::kSlice_s + 0.05);
}

}  // namespace
}  // namespace rivermap::replay
