#include "client/sensors/nmea_device.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <thread>

#include "client/sensors/serial_port.hpp"
#include "shared/core/clocks.hpp"
#include "shared/core/input_error.hpp"

namespace rivermap::sensors {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kReadChunk = 4096;
constexpr int kLongestWait_ms = 100;  // so retries and silence checks stay timely

std::string seconds(double value_s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f s", value_s);
  return text;
}

}  // namespace

NmeaDeviceReader::NmeaDeviceReader(NmeaDeviceSettings settings, LinkEventHandler on_event)
    : settings_(std::move(settings)), on_event_(std::move(on_event)), reconnector_(settings_.retry) {
  if (!isSerialBaud(settings_.baud))
    throw InputError("NMEA device " + settings_.device.string() + ": baud " + std::to_string(settings_.baud) +
                     " is not one of 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600");
}

NmeaDeviceReader::~NmeaDeviceReader() {
  if (fd_ >= 0) ::close(fd_);
}

void NmeaDeviceReader::tryOpen() {
  if (!reconnector_.due()) return;
  const std::string name = settings_.device.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  std::string why;
  if (fd < 0) why = std::strerror(errno);
  const bool tty = fd >= 0 && ::isatty(fd);
  if (tty && !configureSerial(fd, settings_.baud, why)) {
    ::close(fd);
  } else if (fd >= 0) {
    struct stat info {};
    is_regular_ = ::fstat(fd, &info) == 0 && S_ISREG(info.st_mode);
    is_tty_ = tty;
    fd_ = fd;
    silent_s_ = 0.0;
    reconnector_.connected();
    ++link_.connects;
    if (on_event_) on_event_("NMEA " + name + ": opened" + (tty ? " at " + std::to_string(settings_.baud) + " baud" : ""));
    return;
  }
  ++link_.failed_attempts;
  link_.last_error = why;
  const double delay_s = reconnector_.failed();
  if (on_event_) on_event_("NMEA " + name + ": cannot open (" + why + "), retry in " + seconds(delay_s));
}

void NmeaDeviceReader::lose(const std::string& why) {
  ::close(fd_);
  fd_ = -1;
  // A line cut by the loss stays in the parser: the next '$' starts a new sentence and the cut one is counted.
  ++link_.losses;
  link_.last_error = why;
  const double delay_s = reconnector_.failed();
  if (on_event_) on_event_("NMEA " + settings_.device.string() + ": lost (" + why + "), retry in " + seconds(delay_s));
}

void NmeaDeviceReader::poll(double timeout_s, std::vector<nmea::GnssFix>& completed) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  char buffer[kReadChunk];
  for (auto now = Clock::now(); now < deadline && !finished_; now = Clock::now()) {
    const int wait_ms = std::min<int>(kLongestWait_ms,
        static_cast<int>(std::ceil(std::chrono::duration<double, std::milli>(deadline - now).count())));
    if (fd_ < 0) {
      tryOpen();
      if (fd_ < 0) std::this_thread::sleep_for(std::chrono::milliseconds(wait_ms));
      continue;
    }
    pollfd ready{fd_, POLLIN, 0};
    const int events = ::poll(&ready, 1, is_regular_ ? 0 : wait_ms);
    if (events == 0) {
      silent_s_ += wait_ms / 1000.0;
      if (is_tty_ && silent_s_ > settings_.silence_timeout_s) lose("silent for " + seconds(silent_s_));
      continue;
    }
    const ssize_t n = ::read(fd_, buffer, sizeof(buffer));
    if (n > 0) {
      silent_s_ = 0.0;
      last_input_s_ = steadySeconds();
      // Raw receiver bytes: UBX / RTCM 3 frames between the sentences are skipped by their length.
      parser_.feedBytes(std::string_view(buffer, static_cast<std::size_t>(n)), completed);
    } else if (n == 0 && is_regular_) {
      parser_.finish(completed);  // also the last line, if no line end ended it
      finished_ = true;
    } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
      lose(n == 0 ? "hung up" : std::strerror(errno));  // unplugged USB: EIO; closed pty or FIFO writer: 0
    }
  }
}

}  // namespace rivermap::sensors
