#include "client/replay/fault_settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace {

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

void checkProbability(double p, const std::string& option) {
  if (!(p >= 0.0 && p <= 1.0))
    throw InputError(option + " " + number(p) + ": a fraction of packets must lie in [0, 1]");
}

std::string known(const std::vector<std::string>& lidars) {
  std::ostringstream text;
  for (const auto& name : lidars) text << (text.tellp() > 0 ? ", " : "") << name;
  return lidars.empty() ? "there is none" : "LiDARs: " + text.str();
}

void checkLidar(const std::string& name, const std::string& option, const std::vector<std::string>& lidars) {
  if (std::find(lidars.begin(), lidars.end(), name) == lidars.end())
    throw InputError(option + ": no LiDAR named '" + name + "' is played (" + known(lidars) + ")");
}

void checkSilence(const SilenceWindow& silence, const std::vector<std::string>& lidars, bool has_gnss) {
  const bool gnss = silence.stream == kGnssStreamName;
  const std::string option = gnss ? "--gnss-silence" : "--lidar-silence " + silence.stream;
  if (!(std::isfinite(silence.from_s) && std::isfinite(silence.to_s) && silence.from_s <= silence.to_s))
    throw InputError(option + ": the window " + number(silence.from_s) + " .. " + number(silence.to_s) +
                     " s ends before it starts");
  if (gnss && !has_gnss) throw InputError(option + ": no GNSS log is played (give --nmea-pty or --nmea-udp)");
  if (!gnss) checkLidar(silence.stream, option, lidars);
}

}  // namespace

void validateFaults(const FaultSettings& faults, const std::vector<std::string>& lidars, bool has_gnss) {
  checkProbability(faults.drop_fraction, "--drop");
  checkProbability(faults.reorder_probability, "--reorder");
  for (const auto& silence : faults.silences) checkSilence(silence, lidars, has_gnss);
  for (const auto& jump : faults.clock_jumps) {
    const std::string option = "--clock-jump " + jump.lidar;
    if (!std::isfinite(jump.at_s) || !std::isfinite(jump.jump_s)) throw InputError(option + ": not a number");
    checkLidar(jump.lidar, option, lidars);
  }
}

}  // namespace rivermap::replay
