#pragma once
// Live GNSS from gpsd through its own client library (libgps: gps_open, gps_stream, gps_waiting, gps_read),
// so that any receiver gpsd speaks to (u-blox, Septentrio, NovAtel, plain NMEA) works. TPV reports become
// GnssFix epochs: TPVs with the same time belong to one epoch (gpsd reports after each sentence, repeating and
// completing the fix), GST reports add the accuracy. The solution kind comes from TPV mode and status:
// mode < 2 is no fix; status 2 DGPS, 3 RTK fixed, 4 RTK float, 5/6 dead reckoning; otherwise single.
// Losing gpsd is reported and retried with backoff; poll() never throws for it.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "client/sensors/reconnect.hpp"
#include "shared/nmea/gnss_fix.hpp"

namespace rivermap::sensors {

struct GpsdSettings {
  std::string host = "127.0.0.1";
  std::string port = "2947";
  RetrySettings retry;
  double silence_timeout_s = 5.0;  ///< a connected gpsd silent this long is treated as lost and reconnected
};

struct GpsdStats {
  std::size_t tpv = 0, gst = 0, other_reports = 0, epochs = 0;
};

class GpsdClient {
 public:
  explicit GpsdClient(GpsdSettings settings = {}, LinkEventHandler on_event = {});
  ~GpsdClient();
  GpsdClient(const GpsdClient&) = delete;
  GpsdClient& operator=(const GpsdClient&) = delete;

  /// Waits up to `timeout_s` for reports and appends the epochs they complete. Connects (or reconnects, after
  /// the backoff delay) as needed.
  void poll(double timeout_s, std::vector<nmea::GnssFix>& completed);
  /// Completes the epoch in progress.
  void finish(std::vector<nmea::GnssFix>& completed);

  bool connected() const;
  const LinkStats& link() const { return link_; }
  const GpsdStats& stats() const { return stats_; }
  /// Monotonic host time of the last TPV or GST report (of any epoch); -inf before the first.
  double lastInput_s() const { return last_input_s_; }

 private:
  struct Session;
  void tryConnect();
  void lose(const std::string& why);
  void readReport(std::vector<nmea::GnssFix>& completed);
  std::string name() const { return settings_.host + ":" + settings_.port; }

  GpsdSettings settings_;
  LinkEventHandler on_event_;
  Reconnector reconnector_;
  std::unique_ptr<Session> session_;
  LinkStats link_;
  GpsdStats stats_;
  bool have_epoch_ = false;
  double last_input_s_ = -std::numeric_limits<double>::infinity();
  long long epoch_time_ms_ = 0;
  nmea::GnssFix epoch_;
};

}  // namespace rivermap::sensors
