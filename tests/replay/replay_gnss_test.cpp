// The GNSS log through the pseudo-terminal: the pass's NMEA lines arrive at the symlinked pty byte for byte, in
// order, each epoch at its time; the client's serial reader (sensors::NmeaDeviceReader) opened on the symlink
// gets the same fixes as the log reader, less the epochs of a --gnss-silence; the symlink goes at the end.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "client/replay/nmea_line_stamps.hpp"
#include "client/replay/replay_session.hpp"
#include "client/sensors/nmea_device.hpp"
#include "shared/nmea/nmea_log.hpp"
#include "tests/replay/replay_test_support.hpp"
#include "tests/support/test_support.hpp"

namespace rivermap::replay {
namespace {

namespace fs = std::filesystem;

std::string fileText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class replay_GnssPty : public rivermap::test::TempDirTest {
 protected:
  ReplayConfig gnssOnly(const fs::path& pass) {
    ReplayConfig config;
    config.pass = pass;
    config.skip_lidars = {"vlp32c", "vlp16"};
    config.nmea_pty = path("gnss0");
    config.play.rate = 4.0;
    return config;
  }
};

struct Chunk {
  double arrival_s;
  std::string bytes;
};

// Reads the slave until the replay closes the master (EIO or end of file).
std::vector<Chunk> readUntilHangUp(int fd) {
  std::vector<Chunk> chunks;
  char buffer[4096];
  for (;;) {
    pollfd ready{fd, POLLIN, 0};
    if (::poll(&ready, 1, 5000) <= 0) break;
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n <= 0) break;
    chunks.push_back({monotonicNow_s(), std::string(buffer, static_cast<std::size_t>(n))});
  }
  return chunks;
}

TEST_F(replay_GnssPty, LinesArriveInOrderWithTheirContentAndTime) {
  const fs::path pass = test::generateTinyPass(path("sim"), 3.0, false);
  const fs::path log = pass / "gnss" / "gnss.nmea";
  auto session = std::make_unique<ReplaySession>(gnssOnly(pass));
  ASSERT_TRUE(fs::is_symlink(path("gnss0")));
  const int fd = ::open(path("gnss0").c_str(), O_RDONLY | O_NOCTTY);
  ASSERT_GE(fd, 0);
  std::vector<Chunk> chunks;
  std::thread reader([&] { chunks = readUntilHangUp(fd); });
  std::atomic<bool> stop{false};
  const PlayReport report = session->play(stop);
  EXPECT_EQ(session->pty()->stats().unread, 0u);
  EXPECT_EQ(session->pty()->stats().overrun, 0u);
  EXPECT_EQ(session->pty()->stats().written, report.streams.at(0).sentTotal());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // the reader has everything
  session.reset();                                              // closes the master: the reader sees the hang-up
  reader.join();
  ::close(fd);
  EXPECT_FALSE(fs::exists(fs::symlink_status(path("gnss0"))));  // removed with the session
  std::string text;
  for (const auto& chunk : chunks) text += chunk.bytes;
  EXPECT_EQ(text, fileText(log));  // every line, in order, CR LF, byte for byte

  // Each line arrived at its stamp / rate after the first (lines of one epoch come together).
  const auto stamped = readStampedNmeaLines(log);
  std::size_t line = 0, at = 0;
  double worst_s = 0.0;
  for (const auto& chunk : chunks) {
    for (const char c : chunk.bytes) {
      if (c != '\n') continue;
      const double expected_s = chunks.front().arrival_s + (stamped[line].stamp_s - stamped[0].stamp_s) / 4.0;
      worst_s = std::max(worst_s, std::abs(chunk.arrival_s - expected_s));
      ++line;
    }
    at += chunk.bytes.size();
  }
  EXPECT_EQ(line, stamped.size());
  std::printf("[ pty ] %zu lines, %zu bytes; worst arrival error %.3f ms at rate 4\n", line, at, worst_s * 1e3);
  EXPECT_LT(worst_s, 0.01);
}

TEST_F(replay_GnssPty, SerialReaderGetsTheLogsFixesLessTheSilence) {
  const fs::path pass = test::generateTinyPass(path("sim"), 3.0, false);
  const auto from_log = nmea::readNmeaLog(pass / "gnss" / "gnss.nmea");
  ReplayConfig config = gnssOnly(pass);
  config.faults.silences.push_back({kGnssStreamName, 1.0, 2.0});
  ReplaySession session(config);
  sensors::NmeaDeviceSettings device;
  device.device = path("gnss0");
  sensors::NmeaDeviceReader reader(device);
  std::vector<nmea::GnssFix> fixes;
  reader.poll(0.1, fixes);
  ASSERT_TRUE(reader.connected());
  std::atomic<bool> done{false}, stop{false};
  std::thread polling([&] {
    while (!done.load()) reader.poll(0.05, fixes);
  });
  const PlayReport report = session.play(stop);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  done.store(true);
  polling.join();
  reader.finish(fixes);
  std::vector<nmea::GnssFix> expected;
  for (const auto& fix : from_log)
    if (!(fix.stamp_s - from_log.front().stamp_s >= 1.0 && fix.stamp_s - from_log.front().stamp_s < 2.0))
      expected.push_back(fix);
  ASSERT_EQ(fixes.size(), expected.size());
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    EXPECT_EQ(fixes[i].stamp_s, expected[i].stamp_s);
    EXPECT_EQ(fixes[i].latitude_deg, expected[i].latitude_deg);
    EXPECT_EQ(fixes[i].kind, expected[i].kind);
  }
  EXPECT_EQ(report.streams.at(0).silenced, 3 * (from_log.size() - expected.size()));  // GGA, RMC, GST per epoch
  EXPECT_EQ(reader.parser().stats().bad_checksum + reader.parser().stats().malformed, 0u);
}

TEST_F(replay_GnssPty, OverUdpEachLineIsOneDatagram) {
  const fs::path pass = test::generateTinyPass(path("sim"), 1.0, false);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof(local)), 0);
  socklen_t length = sizeof(local);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length);
  ReplayConfig config = gnssOnly(pass);
  config.nmea_pty.clear();
  config.nmea_udp = HostPort{"127.0.0.1", ntohs(local.sin_port)};
  config.play.rate = 8.0;
  ReplaySession session(config);
  std::atomic<bool> stop{false};
  const PlayReport report = session.play(stop);
  std::string text;
  std::size_t datagrams = 0;
  char buffer[2048];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof(buffer), 0)) > 0; ++datagrams) {
    const std::string line(buffer, static_cast<std::size_t>(n));
    EXPECT_EQ(line.substr(line.size() - 2), "\r\n");
    EXPECT_EQ(line.find('\n'), line.size() - 1);  // one line per datagram
    text += line;
  }
  ::close(fd);
  EXPECT_EQ(datagrams, report.streams.at(0).sentTotal());
  EXPECT_EQ(datagrams, 18u);  // 6 epochs in 1 s, 3 sentences each
  EXPECT_EQ(text, fileText(pass / "gnss" / "gnss.nmea"));
}

}  // namespace
}  // namespace rivermap::replay
