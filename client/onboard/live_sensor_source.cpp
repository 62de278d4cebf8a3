#include "client/onboard/live_sensor_source.hpp"

#include "shared/core/clocks.hpp"

namespace rivermap::onboard {

namespace {
constexpr double kPoll_s = 0.025;  ///< receiver threads look at the stop flag this often
}  // namespace

LiveSensorSource::LiveSensorSource(const LiveSettings& settings, sensors::LinkEventHandler on_event)
    : settings_(settings), waiting_sweeps_(settings.lidars.size(), 0), dropped_(settings.lidars.size(), 0),
      lidar_health_(settings.lidars.size()) {
  for (const auto& lidar : settings.lidars) receivers_.push_back(std::make_unique<LidarReceiver>(lidar, settings.packet_tap));
  gnss_ = std::make_unique<GnssReceiver>(settings.gnss, std::move(on_event));
  gnss_health_.source = gnss_->name();
  for (std::size_t i = 0; i < receivers_.size(); ++i) {
    lidar_health_[i] = receivers_[i]->health();
    threads_.emplace_back([this, i] { lidarLoop(i); });
  }
  if (settings.gnss.kind != LiveGnssSettings::Kind::kNone) threads_.emplace_back([this] { gnssLoop(); });
}

LiveSensorSource::~LiveSensorSource() {
  stop_ = true;
  for (auto& thread : threads_) thread.join();
}

void LiveSensorSource::lidarLoop(std::size_t index) {
  LidarReceiver& receiver = *receivers_[index];
  while (!stop_) {
    receiver.poll(kPoll_s, [&](LidarSweep&& sweep) { pushSweep(index, std::move(sweep)); });
    const LidarHealth health = receiver.health();
    std::lock_guard<std::mutex> lock(mutex_);
    lidar_health_[index] = health;
  }
}

void LiveSensorSource::pushSweep(std::size_t index, LidarSweep&& sweep) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (waiting_sweeps_[index] >= settings_.max_waiting_sweeps) {  // behind: the oldest of this LiDAR goes
      for (auto it = queue_.begin(); it != queue_.end(); ++it)
        if (auto* waiting = std::get_if<LidarSweep>(&*it); waiting && waiting->lidar == sweep.lidar) {
          queue_.erase(it);
          --waiting_sweeps_[index];
          ++dropped_[index];
          break;
        }
    }
    queue_.emplace_back(std::move(sweep));
    ++waiting_sweeps_[index];
  }
  ready_.notify_one();
}

void LiveSensorSource::gnssLoop() {
  std::vector<GnssEpoch> epochs;
  while (!stop_) {
    epochs.clear();
    gnss_->poll(kPoll_s, epochs);
    if (epochs.empty()) continue;
    if (settings_.epoch_tap)
      for (const auto& epoch : epochs) settings_.epoch_tap(epoch.fix);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& epoch : epochs) {
        gnss_health_.last_epoch_host_s = epoch.received_host_s;
        ++gnss_health_.epochs;
        std::size_t waiting = 0;
        for (const auto& e : queue_) waiting += std::holds_alternative<GnssEpoch>(e) ? 1 : 0;
        if (waiting < settings_.max_waiting_epochs) queue_.emplace_back(std::move(epoch));
      }
    }
    ready_.notify_one();
  }
}

bool LiveSensorSource::next(SensorEvent& event, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return !queue_.empty(); })) return false;
  event = std::move(queue_.front());
  queue_.pop_front();
  if (const auto* sweep = std::get_if<LidarSweep>(&event))
    for (std::size_t i = 0; i < settings_.lidars.size(); ++i)
      if (settings_.lidars[i].name == sweep->lidar) --waiting_sweeps_[i];
  return true;
}

SensorHealth LiveSensorSource::health() const {
  std::lock_guard<std::mutex> lock(mutex_);
  SensorHealth health;
  health.lidars = lidar_health_;
  for (std::size_t i = 0; i < health.lidars.size(); ++i) health.lidars[i].sweeps_dropped = dropped_[i];
  health.gnss = gnss_health_;
  return health;
}

std::vector<std::pair<std::uint16_t, std::uint16_t>> LiveSensorSource::boundPorts() const {
  std::vector<std::pair<std::uint16_t, std::uint16_t>> ports;
  for (const auto& receiver : receivers_) ports.emplace_back(receiver->udp().dataPort(), receiver->udp().positionPort());
  return ports;
}

}  // namespace rivermap::onboard
