#include "client/onboard/recorded_pass_source.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "shared/core/clocks.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::onboard {

namespace {
constexpr double kPowerOnBefore_s = 1.0;  ///< GNSS epochs from this long before the first sweep
}  // namespace

RecordedPassSource::RecordedPassSource(const dataset::PassDataset& pass, const RecordedPassSettings& settings)
    : pass_(pass), settings_(settings) {
  const auto& frames = pass.frames(settings.lidar);
  sweep_duration_s_ = 1.0 / pass.manifest().lidar(settings.lidar).rate_hz;
  next_sweep_ = std::min(settings.first_frame, frames.size());
  end_sweep_ = settings.max_frames ? std::min(frames.size(), next_sweep_ + settings.max_frames) : frames.size();
  recording_start_s_ = next_sweep_ < frames.size() ? frames[next_sweep_].stamp_s - kPowerOnBefore_s : 0.0;
  // The boat is on from a second before its first sweep to the end of its last (--frames).
  const double recording_end_s =
      settings.max_frames && end_sweep_ > next_sweep_ ? frames[end_sweep_ - 1].stamp_s + sweep_duration_s_ : 1e300;
  for (const auto& fix : nmea::readNmeaLog(pass.resolve(pass.manifest().gnss.log)))
    if (std::isfinite(fix.stamp_s) && fix.stamp_s >= recording_start_s_ && fix.stamp_s <= recording_end_s) fixes_.push_back(fix);
  std::stable_sort(fixes_.begin(), fixes_.end(), [](const auto& a, const auto& b) { return a.stamp_s < b.stamp_s; });
  health_.lidars.push_back({});
  health_.lidars.back().lidar = settings.lidar;
  health_.gnss.source = "log " + pass.resolve(pass.manifest().gnss.log).string();
}

double RecordedPassSource::availableAt(bool sweep) const {
  if (sweep) return next_sweep_ < end_sweep_ ? pass_.frames(settings_.lidar)[next_sweep_].stamp_s + sweep_duration_s_ : 1e300;
  return next_fix_ < fixes_.size() ? fixes_[next_fix_].stamp_s : 1e300;
}

// Sleeps until the recording reaches `recording_s` at the requested rate; false when that is past `timeout_s`.
bool RecordedPassSource::waitUntil(double recording_s, double timeout_s) {
  if (settings_.rate <= 0.0) return true;
  const double now_s = steadySeconds();
  if (host_start_s_ < 0.0) host_start_s_ = now_s;
  const double due_s = host_start_s_ + (recording_s - recording_start_s_) / settings_.rate;
  if (due_s - now_s > timeout_s) {
    std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, timeout_s)));
    return false;
  }
  if (due_s > now_s) std::this_thread::sleep_for(std::chrono::duration<double>(due_s - now_s));
  return true;
}

bool RecordedPassSource::next(SensorEvent& event, double timeout_s) {
  if (finished()) return false;
  const bool sweep = availableAt(true) <= availableAt(false);
  if (!waitUntil(availableAt(sweep), timeout_s)) return false;
  if (!sweep) {
    event = GnssEpoch{fixes_[next_fix_++], steadySeconds()};
    health_.gnss.last_epoch_host_s = std::get<GnssEpoch>(event).received_host_s;
    ++health_.gnss.epochs;
    return true;
  }
  // The cloud buffer travels with the event; reuse the caller's when it hands one back.
  LidarSweep* out = std::get_if<LidarSweep>(&event);
  if (!out) out = &event.emplace<LidarSweep>();
  out->lidar = settings_.lidar;
  out->stamp_s = pass_.frames(settings_.lidar)[next_sweep_].stamp_s;
  pass_.loadFrame(settings_.lidar, next_sweep_++, out->cloud);
  out->complete_host_s = steadySeconds();
  LidarHealth& lidar = health_.lidars.front();
  lidar.last_sweep_host_s = out->complete_host_s;
  ++lidar.sweeps;
  return true;
}

}  // namespace rivermap::onboard
