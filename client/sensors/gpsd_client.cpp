#include "client/sensors/gpsd_client.hpp"

#include <gps.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "shared/core/clocks.hpp"

namespace rivermap::sensors {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kSecondsPerDay = 86400.0;
constexpr auto kLongestWait = std::chrono::milliseconds(100);  // so retries and silence checks stay timely

nmea::SolutionKind kindOf(const gps_fix_t& fix) {
  if (fix.mode < MODE_2D) return nmea::SolutionKind::kNone;
  switch (fix.status) {
    case STATUS_DGPS_FIX: return nmea::SolutionKind::kDgps;
    case STATUS_RTK_FIX: return nmea::SolutionKind::kRtkFixed;
    case STATUS_RTK_FLT: return nmea::SolutionKind::kRtkFloat;
    case STATUS_DR:
    case STATUS_GNSSDR: return nmea::SolutionKind::kDeadReckoning;
    case STATUS_SIM: return nmea::SolutionKind::kSimulated;
    case STATUS_PPS_FIX: return nmea::SolutionKind::kPps;
    default: return nmea::SolutionKind::kSingle;
  }
}

long long milliseconds(const timespec_t& time) {
  return static_cast<long long>(time.tv_sec) * 1000 + static_cast<long long>(std::llround(static_cast<double>(time.tv_nsec) / 1e6));
}

void setIfFinite(double& target, double value) {
  if (std::isfinite(value)) target = value;
}

std::string seconds(double value_s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f s", value_s);
  return text;
}

}  // namespace

struct GpsdClient::Session {
  gps_data_t data{};
  bool open = false;
  Clock::time_point last_report = Clock::now();
  ~Session() {
    if (!open) return;
    gps_stream(&data, WATCH_DISABLE, nullptr);
    gps_close(&data);
  }
};

GpsdClient::GpsdClient(GpsdSettings settings, LinkEventHandler on_event)
    : settings_(std::move(settings)), on_event_(std::move(on_event)), reconnector_(settings_.retry) {}

GpsdClient::~GpsdClient() = default;

bool GpsdClient::connected() const { return session_ != nullptr; }

void GpsdClient::tryConnect() {
  if (!reconnector_.due()) return;
  auto session = std::make_unique<Session>();
  if (gps_open(settings_.host.c_str(), settings_.port.c_str(), &session->data) != 0) {
    ++link_.failed_attempts;
    link_.last_error = gps_errstr(errno);
    const double delay_s = reconnector_.failed();
    if (on_event_) on_event_("gpsd " + name() + ": cannot connect (" + link_.last_error + "), retry in " + seconds(delay_s));
    return;
  }
  session->open = true;
  if (gps_stream(&session->data, WATCH_ENABLE | WATCH_JSON, nullptr) != 0) {
    ++link_.failed_attempts;
    link_.last_error = "cannot start the watch";
    const double delay_s = reconnector_.failed();
    if (on_event_) on_event_("gpsd " + name() + ": " + link_.last_error + ", retry in " + seconds(delay_s));
    return;
  }
  session->last_report = Clock::now();
  session_ = std::move(session);
  reconnector_.connected();
  ++link_.connects;
  if (on_event_) on_event_("gpsd " + name() + ": connected");
}

void GpsdClient::lose(const std::string& why) {
  session_.reset();
  ++link_.losses;
  link_.last_error = why;
  const double delay_s = reconnector_.failed();
  if (on_event_) on_event_("gpsd " + name() + ": lost (" + why + "), retry in " + seconds(delay_s));
}

void GpsdClient::poll(double timeout_s, std::vector<nmea::GnssFix>& completed) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  for (auto now = Clock::now(); now < deadline; now = Clock::now()) {
    const auto wait = std::min<Clock::duration>(deadline - now, kLongestWait);
    if (!session_) {
      tryConnect();
      if (!session_) std::this_thread::sleep_for(wait);
      continue;
    }
    const auto wait_us = std::chrono::duration_cast<std::chrono::microseconds>(wait).count();
    if (!gps_waiting(&session_->data, static_cast<int>(wait_us))) {
      const double silent_s = std::chrono::duration<double>(Clock::now() - session_->last_report).count();
      if (silent_s > settings_.silence_timeout_s) lose("silent for " + seconds(silent_s));
      continue;
    }
    readReport(completed);
  }
}

void GpsdClient::readReport(std::vector<nmea::GnssFix>& completed) {
  char message[4096] = {};
  if (gps_read(&session_->data, message, sizeof(message) - 1) < 0) {
    lose(errno != 0 ? std::strerror(errno) : "connection closed");
    return;
  }
  session_->last_report = Clock::now();
  const gps_data_t& data = session_->data;
  const bool tpv = std::strstr(message, "\"class\":\"TPV\"") != nullptr;
  const bool gst = std::strstr(message, "\"class\":\"GST\"") != nullptr;
  if (!tpv && !gst) {
    ++stats_.other_reports;
    return;
  }
  last_input_s_ = steadySeconds();
  const timespec_t& time = tpv ? data.fix.time : data.gst.utctime;
  if (time.tv_sec == 0 && time.tv_nsec == 0) return;  // no time yet: cannot place it in an epoch
  const long long time_ms = milliseconds(time);
  if (have_epoch_ && time_ms != epoch_time_ms_) finish(completed);
  if (!have_epoch_) {
    have_epoch_ = true;
    epoch_time_ms_ = time_ms;
    epoch_ = nmea::GnssFix{};
    epoch_.stamp_s = static_cast<double>(time_ms) / 1000.0;
    epoch_.time_of_day_s = std::fmod(epoch_.stamp_s, kSecondsPerDay);
  }
  if (gst) {
    ++stats_.gst;
    setIfFinite(epoch_.gst_rms_m, data.gst.rms_deviation);
    setIfFinite(epoch_.sigma_latitude_m, data.gst.lat_err_deviation);
    setIfFinite(epoch_.sigma_longitude_m, data.gst.lon_err_deviation);
    setIfFinite(epoch_.sigma_altitude_m, data.gst.alt_err_deviation);
    return;
  }
  ++stats_.tpv;
  // Later TPVs of an epoch repeat and complete the earlier ones: the last word wins, gaps keep what was known.
  epoch_.kind = kindOf(data.fix);
  if (epoch_.kind == nmea::SolutionKind::kNone) return;
  setIfFinite(epoch_.latitude_deg, data.fix.latitude);
  setIfFinite(epoch_.longitude_deg, data.fix.longitude);
  if (data.fix.mode >= MODE_3D) setIfFinite(epoch_.altitude_msl_m, data.fix.altMSL);
  setIfFinite(epoch_.geoid_separation_m, data.fix.geoid_sep);
  setIfFinite(epoch_.speed_mps, data.fix.speed);
  setIfFinite(epoch_.course_deg, data.fix.track);
  if (data.satellites_used > 0) epoch_.satellites_used = data.satellites_used;
}

void GpsdClient::finish(std::vector<nmea::GnssFix>& completed) {
  if (!have_epoch_) return;
  have_epoch_ = false;
  if (epoch_.kind == nmea::SolutionKind::kNone) {
    epoch_.latitude_deg = epoch_.longitude_deg = epoch_.altitude_msl_m = nmea::GnssFix::kNaN;
  }
  ++stats_.epochs;
  completed.push_back(epoch_);
}

}  // namespace rivermap::sensors
