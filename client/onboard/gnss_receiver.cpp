#include "client/onboard/gnss_receiver.hpp"

#include <algorithm>
#include <thread>

#include "shared/core/clocks.hpp"

namespace rivermap::onboard {

namespace {
constexpr double kShortestSlice_s = 0.001;
}  // namespace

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

double GnssReceiver::lastInput_s() const {
  if (gpsd_) return gpsd_->lastInput_s();
  if (serial_) return serial_->lastInput_s();
  return -1e300;
}

// Read in slices that end when the epoch in progress will have been quiet for epoch_quiet_s, so that it is
// completed then: after its last sentence or report, however the sentences fall across the caller's polls (an
// epoch whose GST came a few milliseconds after its GGA, in the next poll, was once completed without it).
void GnssReceiver::poll(double timeout_s, std::vector<GnssEpoch>& out) {
  if (!gpsd_ && !serial_) {
    std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
    return;
  }
  const double end_s = steadySeconds() + timeout_s;
  for (double now_s = steadySeconds(); now_s < end_s; now_s = steadySeconds()) {
    const bool pending = lastInput_s() > completed_input_s_;
    const double quiet_due_s = lastInput_s() + settings_.epoch_quiet_s;
    const double slice_s = pending ? std::clamp(quiet_due_s - now_s, kShortestSlice_s, end_s - now_s) : end_s - now_s;
    fixes_.clear();
    if (gpsd_) gpsd_->poll(slice_s, fixes_);
    else serial_->poll(slice_s, fixes_);
    if (lastInput_s() > completed_input_s_ && steadySeconds() - lastInput_s() >= settings_.epoch_quiet_s) {
      if (gpsd_) gpsd_->finish(fixes_);
      else serial_->finish(fixes_);
      completed_input_s_ = lastInput_s();
    }
    const double completed_s = steadySeconds();
    for (auto& fix : fixes_) out.push_back({std::move(fix), completed_s});
  }
}

}  // namespace rivermap::onboard
