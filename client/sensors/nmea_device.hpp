#pragma once
// NMEA 0183 from a serial device (termios: raw 8N1 at a configurable baud rate) or from anything else that can
// be read as a stream (a log file, a FIFO, a pty), through rivermap::nmea::NmeaParser, so bad checksums and
// malformed sentences are counted and skipped exactly as in log files. A device that disappears or hangs up is
// reported and reopened with backoff; poll() never throws for it. A regular file simply ends (finished()).
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "client/sensors/reconnect.hpp"
#include "shared/nmea/gnss_fix.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::sensors {

struct NmeaDeviceSettings {
  std::filesystem::path device;    ///< /dev/ttyUSB0, /dev/ttyACM0, a pty, a FIFO or a log file
  int baud = 115200;               ///< serial devices only: 4800 .. 921600
  RetrySettings retry;
  double silence_timeout_s = 5.0;  ///< a serial device silent this long is reopened (hung USB adapters)
};

class NmeaDeviceReader {
 public:
  /// Throws InputError for a baud rate termios does not have; a missing device is not an error (retried).
  explicit NmeaDeviceReader(NmeaDeviceSettings settings, LinkEventHandler on_event = {});
  ~NmeaDeviceReader();
  NmeaDeviceReader(const NmeaDeviceReader&) = delete;
  NmeaDeviceReader& operator=(const NmeaDeviceReader&) = delete;

  /// Reads what arrives within `timeout_s` and appends the epochs it completes.
  void poll(double timeout_s, std::vector<nmea::GnssFix>& completed);
  /// Completes the epoch in progress.
  void finish(std::vector<nmea::GnssFix>& completed) { parser_.finish(completed); }

  bool connected() const { return fd_ >= 0; }
  bool finished() const { return finished_; }  ///< a regular file was read to its end
  /// Monotonic host time of the last bytes read; -inf before the first.
  double lastInput_s() const { return last_input_s_; }
  const LinkStats& link() const { return link_; }
  const nmea::NmeaParser& parser() const { return parser_; }

 private:
  void tryOpen();
  void lose(const std::string& why);

  NmeaDeviceSettings settings_;
  LinkEventHandler on_event_;
  Reconnector reconnector_;
  nmea::NmeaParser parser_;
  LinkStats link_;
  int fd_ = -1;
  bool is_tty_ = false, is_regular_ = false, finished_ = false;
  double silent_s_ = 0.0;
  double last_input_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace rivermap::sensors
