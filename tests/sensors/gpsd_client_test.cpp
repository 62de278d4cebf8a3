// A real gpsd on loopback: gpsfake (Debian gpsd-clients) feeds a receiver log from the real-data folder through
// a pty into its own gpsd on a port of this test's own, and rivermap's gpsd client must read the same fixes,
// with the same solution kinds, as rivermap's NMEA reader reads from the file. Then gpsd is killed mid-run and
// restarted: the client reports the loss, retries and reads again, never throwing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "client/sensors/gpsd_client.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::sensors {
namespace {

using Clock = std::chrono::steady_clock;
const std::string kGnss = std::string(RIVERMAP_REAL_DATA_DIR) + "/gnss/";

// gpsfake and the gpsd it starts, in a process group of their own, so that stopping ends both.
class Gpsfake {
 public:
  Gpsfake(const std::string& port, const std::string& log, const std::string& cycle_s) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      ::setenv("PATH", "/usr/sbin:/usr/bin:/sbin:/bin", 1);  // gpsfake looks for gpsd on the PATH
      // -s: a fast pty, or 4800 baud paces a 22 kB log over 47 s; -c: seconds between sentences.
      ::execlp("gpsfake", "gpsfake", "-P", port.c_str(), "-1", "-q", "-s", "115200", "-c", cycle_s.c_str(),
               log.c_str(), nullptr);
      std::_Exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ~Gpsfake() { stop(); }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      ::kill(-pid_, SIGKILL);  // gpsd, if gpsfake left it behind
      pid_ = -1;
      return false;
    }
    return true;
  }
  void stop() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

std::string ownPort(int offset) { return std::to_string(21000 + (::getpid() % 4000) * 2 + offset); }

long long timeOfDayMs(const nmea::GnssFix& fix) { return std::llround(fix.time_of_day_s * 1000.0); }

TEST(sensors_Gpsd, SameFixesAndKindsAsTheNmeaReader) {
  const std::string log = kGnss + "nmea-rtk.log";
  const std::string port = ownPort(0);
  std::map<long long, const nmea::GnssFix*> from_file;
  const auto file_fixes = nmea::readNmeaLog(log);
  for (const auto& fix : file_fixes)
    if (fix.hasPosition()) from_file[timeOfDayMs(fix)] = &fix;
  ASSERT_FALSE(from_file.empty());
  const long long last_ms = from_file.rbegin()->first;

  // gpsfake -1 stays up after the log while a client listens. Read until the log's last epoch has come
  // through, or, since gpsd may merge it away, until nothing more came for 10 s. (Breaking off at the first
  // 2 s of silence failed on a loaded machine, where gpsfake pauses that long; waiting for 90 % of the log
  // before breaking off failed in CI, where gpsd merged 13 of 122 epochs: the loop then ran into its deadline
  // and the 30 s silence timeout reconnected.)
  Gpsfake gpsfake(port, log, "0.05");
  GpsdSettings settings;
  settings.port = port;
  settings.retry = {0.1, 0.5};
  settings.silence_timeout_s = 30.0;
  GpsdClient client(settings);
  std::vector<nmea::GnssFix> fixes;
  const auto seen_last = [&] {
    for (const auto& fix : fixes)
      if (timeOfDayMs(fix) == last_ms) return true;
    return false;
  };
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  auto last_growth = Clock::now();
  for (size_t seen = 0; Clock::now() < deadline && !seen_last(); client.poll(0.2, fixes)) {
    if (fixes.size() != seen) seen = fixes.size(), last_growth = Clock::now();
    if (Clock::now() - last_growth > std::chrono::seconds(10)) break;
  }
  client.finish(fixes);
  gpsfake.stop();
  size_t compared = 0, rtk_fixed = 0;
  for (const auto& fix : fixes) {
    if (!fix.hasPosition()) continue;
    const auto found = from_file.find(timeOfDayMs(fix));
    ASSERT_NE(found, from_file.end()) << "gpsd reported a fix at " << fix.time_of_day_s << " s that the log lacks";
    EXPECT_NEAR(fix.latitude_deg, found->second->latitude_deg, 1e-7) << fix.time_of_day_s;
    EXPECT_NEAR(fix.longitude_deg, found->second->longitude_deg, 1e-7) << fix.time_of_day_s;
    EXPECT_EQ(fix.kind, found->second->kind) << fix.time_of_day_s;
    EXPECT_NEAR(fix.stamp_s, found->second->stamp_s, 1e-3) << fix.time_of_day_s;
    rtk_fixed += fix.kind == nmea::SolutionKind::kRtkFixed;
    ++compared;
  }
  std::printf("[ gpsd ] %zu epochs from gpsd, %zu with a position compared with %zu from the file (%zu RTK fixed); "
              "%zu TPV, %zu GST reports\n", fixes.size(), compared, from_file.size(), rtk_fixed, client.stats().tpv,
              client.stats().gst);
  // Fed at the receiver's own pace (a GGA + RMC pair per 0.1 s epoch), gpsd reports nearly every epoch; it
  // still merges a few where its cycle detection straddles two (measured: 112 of 122 on a quiet machine, 109
  // in a CI run), and before the first RMC it has no date, so no time. A subset, then, but every fix in it
  // the same as the file reader's.
  EXPECT_GE(compared, from_file.size() * 85 / 100);
  EXPECT_GT(rtk_fixed, 0u);
  EXPECT_EQ(client.link().connects, 1u);
}

TEST(sensors_Gpsd, LossOfGpsdIsReportedAndRetried) {
  const std::string log = kGnss + "ublox-zed-f9p-nmea.log";
  const std::string port = ownPort(1);
  GpsdSettings settings;
  settings.port = port;
  settings.retry = {0.1, 0.4};
  std::vector<std::string> events;
  GpsdClient client(settings, [&](const std::string& message) { events.push_back(message); });
  std::vector<nmea::GnssFix> fixes;

  client.poll(0.3, fixes);  // nobody listens yet: failed attempts, no exception
  EXPECT_FALSE(client.connected());
  EXPECT_GE(client.link().failed_attempts, 1u);

  auto gpsfake = std::make_unique<Gpsfake>(port, log, "0.02");
  for (auto deadline = Clock::now() + std::chrono::seconds(15); fixes.size() < 5 && Clock::now() < deadline;)
    client.poll(0.2, fixes);
  ASSERT_GE(fixes.size(), 5u) << "no fixes through gpsd";
  gpsfake->stop();  // mid-run
  client.poll(1.0, fixes);
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.link().losses, 1u);

  const size_t before_restart = fixes.size();
  gpsfake = std::make_unique<Gpsfake>(port, log, "0.02");
  for (auto deadline = Clock::now() + std::chrono::seconds(15); fixes.size() < before_restart + 5 && Clock::now() < deadline;)
    client.poll(0.2, fixes);
  EXPECT_GE(fixes.size(), before_restart + 5) << "no fixes after gpsd came back";
  EXPECT_EQ(client.link().connects, 2u);
  // This log has GST: gpsd's GST reports carry the same 1-sigma errors as the sentences.
  std::map<long long, const nmea::GnssFix*> from_file;
  const auto file_fixes = nmea::readNmeaLog(log);
  for (const auto& fix : file_fixes) from_file[timeOfDayMs(fix)] = &fix;
  size_t gst_compared = 0;
  for (const auto& fix : fixes) {
    const auto found = from_file.find(timeOfDayMs(fix));
    if (!std::isfinite(fix.sigma_latitude_m) || found == from_file.end()) continue;
    EXPECT_NEAR(fix.sigma_latitude_m, found->second->sigma_latitude_m, 1e-3);
    EXPECT_NEAR(fix.sigma_longitude_m, found->second->sigma_longitude_m, 1e-3);
    ++gst_compared;
  }
  EXPECT_GT(gst_compared, 0u);
  bool reported_loss = false;
  for (const auto& event : events) reported_loss |= event.find("lost") != std::string::npos;
  EXPECT_TRUE(reported_loss);
  std::printf("[ gpsd ] link: %zu connects, %zu losses, %zu failed attempts; %zu epochs\n", client.link().connects,
              client.link().losses, client.link().failed_attempts, fixes.size());
}

}  // namespace
}  // namespace rivermap::sensors
