// The parts of the replay one at a time: option values, the sensor clock jump, seeded faults, NMEA line stamps,
// the capture stream's buffer and seek, and the player's merge, window (--from, --duration), start check and
// stop, with in-memory streams and a sink that notes when each message left.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "client/replay/capture_stream.hpp"
#include "client/replay/fault_filter.hpp"
#include "client/replay/looped_stream.hpp"
#include "client/replay/nmea_time_shift.hpp"
#include "client/replay/nmea_line_stamps.hpp"
#include "client/replay/nmea_stream.hpp"
#include "client/replay/replay_options.hpp"
#include "client/replay/replay_sources.hpp"
#include "client/replay/stream_player.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "shared/nmea/nmea_sentence.hpp"
#include "shared/velodyne/velodyne_packet.hpp"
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

// A receiver's output latency: every line of an epoch goes out that long after the epoch, its text unchanged.
TEST_F(replay_NmeaLineStamps, ALatencyDelaysEveryLineAndLeavesItsText) {
  const auto pass = test::generateTinyPass(path("sim"), 2.0, false);
  const auto lines = readStampedNmeaLines(pass / "gnss" / "gnss.nmea");
  NmeaStream stream(pass / "gnss" / "gnss.nmea", 0.12);
  TimedMessage message;
  std::size_t i = 0;
  for (; stream.next(message); ++i) {
    ASSERT_LT(i, lines.size());
    EXPECT_NEAR(message.stamp_s, lines[i].stamp_s + 0.12, 1e-9);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(message.data), message.size), lines[i].text + "\r\n");
  }
  EXPECT_EQ(i, lines.size());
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
  const double before_play_s = monotonicNow_s();  // playback time 0 is no earlier than this
  const auto report = player.play(stop);
  ASSERT_FALSE(sink.sent.empty());
  for (std::size_t i = 1; i < sink.sent.size(); ++i) EXPECT_LT(sink.sent[i - 1].first, sink.sent[i].first);
  EXPECT_GE(sink.sent.front().first, 100.048);
  EXPECT_LE(sink.sent.back().first, 100.148);
  EXPECT_EQ(report.streams[0].skipped, 5u);       // a: 100.00 .. 100.04
  EXPECT_EQ(report.streams[1].skipped, 3u);       // b: 100.005, .025, .045
  EXPECT_EQ(report.streams[0].sentTotal(), 10u);  // a: 100.05 .. 100.14
  EXPECT_EQ(report.streams[1].sentTotal(), 5u);   // b: 100.065 .. 100.145
  // Each left at its playback time (stamp - origin) on the monotonic clock: never before it (counted from
  // before play() began, which is no later than playback time 0), and not much after it (counted from the
  // first one's departure: a late first message moves nothing else, the deadlines are absolute).
  for (const auto& [stamp, at] : sink.sent) {
    EXPECT_GE(at - before_play_s, stamp - 100.048 - 1e-4);
    EXPECT_LT(at - sink.sent.front().second, stamp - sink.sent.front().first + 0.03);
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

// --- --loops: the NMEA time shift and the looped stream ---------------------------------------------------

TEST(replay_NmeaTimeShift, TimeAndDateMoveWithTheirDigitsAndANewChecksum) {
  const std::string rmc = nmea::withChecksum("GNRMC,235959.80,A,3541.0400,N,13946.4400,E,2.0,90.0,311226,,,R");
  const std::string shifted = shiftNmeaTime(rmc + "\r\n", 0.4);
  EXPECT_EQ(shifted, nmea::withChecksum("GNRMC,000000.20,A,3541.0400,N,13946.4400,E,2.0,90.0,010127,,,R") + "\r\n");
  const std::string gga = nmea::withChecksum("GNGGA,120000.00,3541.0400,N,13946.4400,E,4,12,0.8,1.3,M,36.7,M,1.0,0001");
  EXPECT_EQ(shiftNmeaTime(gga, 161.0), nmea::withChecksum("GNGGA,120241.00,3541.0400,N,13946.4400,E,4,12,0.8,1.3,M,36.7,M,1.0,0001"));
  EXPECT_EQ(shiftNmeaTime(nmea::withChecksum("GPGST,010203,0.5,,,,0.01,0.01,0.02"), 3600.0 * 23),
            nmea::withChecksum("GPGST,000203,0.5,,,,0.01,0.01,0.02")) << "no date: the time of day wraps";
  // Not moved: sentences without a time, a bad checksum, an empty time field.
  const std::string hdt = nmea::withChecksum("GNHDT,90.0,T");
  EXPECT_EQ(shiftNmeaTime(hdt, 10.0), hdt);
  EXPECT_EQ(shiftNmeaTime("$GNGGA,120000.00,,,,,0,0,,,,,,,*00", 10.0), "$GNGGA,120000.00,,,,,0,0,,,,,,,*00");
  const std::string empty_time = nmea::withChecksum("GNGGA,,,,,,0,0,,,,,,,");
  EXPECT_EQ(shiftNmeaTime(empty_time, 10.0), empty_time);
}

/// One data packet, one position packet (echoing `rmc`), one NMEA line at 100.0, 100.1, 100.2 s.
class ThreeMessages : public MessageStream {
 public:
  explicit ThreeMessages(std::uint32_t data_stamp_us) {
    velodyne::DataPacket data;
    data.stamp_us_past_hour = data_stamp_us;
    velodyne::encodeDataPacket(data, data_.data());
    velodyne::PositionPacket position;
    position.stamp_us_past_hour = data_stamp_us + 100000;
    position.pps = velodyne::PpsStatus::kLocked;
    position.nmea = nmea::withChecksum("GPRMC,010000.00,A,3541.0400,N,13946.4400,E,2.0,90.0,311226,,,A");
    velodyne::encodePositionPacket(position, position_.data());
    line_ = nmea::withChecksum("GNGGA,010000.20,3541.0400,N,13946.4400,E,4,12,0.8,1.3,M,36.7,M,1.0,0001") + "\r\n";
  }
  bool next(TimedMessage& out) override {
    if (next_ == 3) return false;
    out.stamp_s = 100.0 + 0.1 * next_;
    out.kind = next_ == 0 ? MessageKind::kLidarData : next_ == 1 ? MessageKind::kLidarPosition : MessageKind::kNmeaLine;
    out.data = next_ == 0 ? data_.data() : next_ == 1 ? position_.data() : reinterpret_cast<std::uint8_t*>(line_.data());
    out.size = next_ == 0 ? data_.size() : next_ == 1 ? position_.size() : line_.size();
    ++next_;
    return true;
  }

 private:
  std::array<std::uint8_t, velodyne::kDataPacketSize> data_{};
  std::array<std::uint8_t, velodyne::kPositionPacketSize> position_{};
  std::string line_;
  int next_ = 0;
};

TEST(replay_LoopedStream, EachLoopIsOnePeriodLaterInEveryClock) {
  const std::uint32_t stamp_us = 3599900000u;  // 0.1 s before the hour: the second loop wraps it
  std::size_t opened = 0;
  const LoopedStream::Opener open = [&] { return ++opened, std::make_unique<ThreeMessages>(stamp_us); };
  EXPECT_DOUBLE_EQ(loopPeriod_s({open}, 0.2), 1.0) << "0.2 s of messages and the gap, rounded up to a second";
  LoopedStream looped(open, 3, 161.0);
  TimedMessage m;
  for (int loop = 0; loop < 3; ++loop) {
    const double shift_s = 161.0 * loop;
    ASSERT_TRUE(looped.next(m));
    EXPECT_DOUBLE_EQ(m.stamp_s, 100.0 + shift_s);
    const auto data = velodyne::parseDataPacket(m.data, m.size);
    ASSERT_TRUE(data);
    EXPECT_EQ(data->stamp_us_past_hour, static_cast<std::uint32_t>((stamp_us + static_cast<std::uint64_t>(shift_s * 1e6)) % 3600000000u));
    ASSERT_TRUE(looped.next(m));
    const auto position = velodyne::parsePositionPacket(m.data, m.size);
    ASSERT_TRUE(position);
    EXPECT_EQ(position->pps, velodyne::PpsStatus::kLocked);
    EXPECT_TRUE(nmea::hasValidChecksum(position->nmea)) << position->nmea;
    EXPECT_NE(position->nmea.find(loop == 0 ? "010000.00" : loop == 1 ? "010241.00" : "010522.00"), std::string::npos) << position->nmea;
    ASSERT_TRUE(looped.next(m));
    const std::string line(reinterpret_cast<const char*>(m.data), m.size);
    EXPECT_NE(line.find(loop == 0 ? "010000.20" : loop == 1 ? "010241.20" : "010522.20"), std::string::npos) << line;
    EXPECT_TRUE(nmea::hasValidChecksum(line)) << line;
  }
  EXPECT_FALSE(looped.next(m));
  EXPECT_EQ(opened, 1u + 3u) << "once for the period, once per loop";
}

}  // namespace
}  // namespace rivermap::replay
