#include "client/onboard/gnss_receiver.hpp"

#include <thread>

#include "shared/core/clocks.hpp"

namespace rivermap::onboard {

GnssReceiver::GnssReceiver(const LiveGnssSettings& settings, sensors::LinkEventHandler on_event) : settings_(settings) {
  if (settings.kind == LiveGnssSettings::Kind::kGpsd) gpsd_ = std::make_unique<sensors::GpsdClient>(settings.gpsd, on_event);
  if (settings.kind == LiveGnssSettings::Kind::kSerial)
    serial_ = std::make_unique<sensors::NmeaDeviceReader>(settings.serial, on_event);
}

std::string GnssReceiver::name() const {
  if (gpsd_) return "gpsd " + settings_.gpsd.host + ":" + settings_.gpsd.port;
  if (serial_) return "serial " + settings_.serial.device.string();
  return "none";
}

void GnssReceiver::poll(double timeout_s, std::vector<GnssEpoch>& out) {
  fixes_.clear();
  const std::size_t before = fixes_.size();
  if (gpsd_) gpsd_->poll(timeout_s, fixes_);
  else if (serial_) serial_->poll(timeout_s, fixes_);
  else std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
  // Nothing completed in this poll: once quiet long enough, complete the epoch in progress.
  quiet_s_ = fixes_.size() == before ? quiet_s_ + timeout_s : 0.0;
  if (quiet_s_ >= settings_.epoch_quiet_s) {
    if (gpsd_) gpsd_->finish(fixes_);
    if (serial_) serial_->finish(fixes_);
    quiet_s_ = 0.0;
  }
  const double now_s = steadySeconds();
  for (auto& fix : fixes_) out.push_back({std::move(fix), now_s});
}

}  // namespace rivermap::onboard
