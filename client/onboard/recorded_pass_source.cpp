#include "client/onboard/recorded_pass_source.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "client/onboard/event_log.hpp"
#include "shared/core/clocks.hpp"
#include "shared/nmea/nmea_log.hpp"

namespace rivermap::onboard {

namespace {

constexpr double kPowerOnBefore_s = 1.0;  ///< GNSS epochs from this long before the first sweep
constexpr double kSameStamp_s = 1e-4;     ///< an event log's stamp and the pass's are the same instant

/// Index of the element whose stamp is `stamp_s` (within kSameStamp_s) in a stamp-sorted range, or npos.
template <typename Range, typename StampOf>
std::size_t findStamp(const Range& range, double stamp_s, StampOf stamp_of) {
  const auto it = std::lower_bound(range.begin(), range.end(), stamp_s - kSameStamp_s,
                                   [&](const auto& element, double t) { return stamp_of(element) < t; });
  if (it == range.end() || std::abs(stamp_of(*it) - stamp_s) > kSameStamp_s) return std::string::npos;
  return static_cast<std::size_t>(it - range.begin());
}

}  // namespace

RecordedPassSource::RecordedPassSource(const dataset::PassDataset& pass, const RecordedPassSettings& settings)
    : pass_(pass), settings_(settings) {
  sweep_duration_s_ = 1.0 / pass.manifest().lidar(settings.lidar).rate_hz;
  if (settings.event_order.empty())
    scheduleByStamps();
  else
    scheduleFromEventLog(settings.event_order);
  health_.lidars.push_back({});
  health_.lidars.back().lidar = settings.lidar;
  health_.gnss.source = settings.event_order.empty() ? "log " + pass.resolve(pass.manifest().gnss.log).string()
                                                     : "event log " + settings.event_order.string();
}

// Sweeps [first, end) and the epochs from a second before the first to the end of the last, merged by the time
// each is there; an epoch stamped at a sweep's last firing comes after that sweep (it needs the quiet time).
void RecordedPassSource::scheduleByStamps() {
  for (const auto& fix : nmea::readNmeaLog(pass_.resolve(pass_.manifest().gnss.log)))
    if (std::isfinite(fix.stamp_s)) fixes_.push_back(fix);
  std::stable_sort(fixes_.begin(), fixes_.end(), [](const auto& a, const auto& b) { return a.stamp_s < b.stamp_s; });
  const auto& frames = pass_.frames(settings_.lidar);
  const std::size_t first = std::min(settings_.first_frame, frames.size());
  const std::size_t end = settings_.max_frames ? std::min(frames.size(), first + settings_.max_frames) : frames.size();
  if (first == end) return;
  recording_start_s_ = frames[first].stamp_s - kPowerOnBefore_s;
  const double recording_end_s = settings_.max_frames ? frames[end - 1].stamp_s + sweep_duration_s_ : 1e300;
  std::size_t fix = std::lower_bound(fixes_.begin(), fixes_.end(), recording_start_s_,
                                     [](const auto& f, double t) { return f.stamp_s < t; }) - fixes_.begin();
  for (std::size_t sweep = first; sweep < end || (fix < fixes_.size() && fixes_[fix].stamp_s <= recording_end_s);) {
    const double sweep_s = sweep < end ? frames[sweep].stamp_s + sweep_duration_s_ : 1e300;
    const double fix_s = fix < fixes_.size() && fixes_[fix].stamp_s <= recording_end_s ? fixes_[fix].stamp_s : 1e300;
    if (sweep_s <= fix_s)
      schedule_.push_back({true, sweep, sweep_s, frames[sweep].stamp_s}), ++sweep;
    else
      schedule_.push_back({false, fix++, fix_s, 0.0});
  }
}

// A sweep keeps the logged stamp (its first firing as decoded, 0.5 us off the index's) and an epoch its logged
// fields (gpsd's rounding): with the index's stamps and the NMEA log's epochs instead, a replay of the tiny
// survey's live run ended up to 2 cm off it under the long cover. Sweeps of other LiDARs are skipped.
void RecordedPassSource::scheduleFromEventLog(const std::filesystem::path& path) {
  const auto& frames = pass_.frames(settings_.lidar);
  for (auto& event : readEventLog(path)) {
    if (!event.sweep) {
      schedule_.push_back({false, fixes_.size(), event.stamp_s, 0.0, event.host_s});
      fixes_.push_back(std::move(event.fix));
      continue;
    }
    if (event.lidar != settings_.lidar) continue;
    const std::size_t frame = findStamp(frames, event.stamp_s, [](const auto& f) { return f.stamp_s; });
    if (frame == std::string::npos)
      ++unmatched_events_;
    else
      schedule_.push_back({true, frame, event.stamp_s + sweep_duration_s_, event.stamp_s, event.host_s});
  }
  if (!schedule_.empty()) recording_start_s_ = schedule_.front().available_s;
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
  const Scheduled& item = schedule_[next_];
  if (!waitUntil(item.available_s, timeout_s)) return false;
  ++next_;
  if (std::isfinite(item.host_s) && !std::isfinite(logged_host_origin_s_)) logged_host_origin_s_ = steadySeconds() - item.host_s;
  const double host_s = std::isfinite(item.host_s) ? logged_host_origin_s_ + item.host_s : steadySeconds();
  if (!item.sweep) {
    event = GnssEpoch{fixes_[item.index], host_s};
    health_.gnss.last_epoch_host_s = std::get<GnssEpoch>(event).received_host_s;
    ++health_.gnss.epochs;
    return true;
  }
  // The cloud buffer travels with the event; reuse the caller's when it hands one back.
  LidarSweep* out = std::get_if<LidarSweep>(&event);
  if (!out) out = &event.emplace<LidarSweep>();
  out->lidar = settings_.lidar;
  out->stamp_s = item.stamp_s;
  pass_.loadFrame(settings_.lidar, item.index, out->cloud);
  out->complete_host_s = host_s;
  LidarHealth& lidar = health_.lidars.front();
  lidar.last_sweep_host_s = out->complete_host_s;
  ++lidar.sweeps;
  return true;
}

}  // namespace rivermap::onboard
