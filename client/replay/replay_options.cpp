#include "client/replay/replay_options.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "shared/core/input_error.hpp"

namespace rivermap::replay {
namespace {

std::vector<std::string> splitColons(const std::string& text) {
  std::vector<std::string> parts(1);
  for (const char c : text) {
    if (c == ':')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  return parts;
}

std::vector<std::string> fields(const std::string& text, std::size_t count, const std::string& option,
                                const std::string& form) {
  auto parts = splitColons(text);
  if (parts.size() != count) throw InputError(option + " " + text + ": expected " + form);
  return parts;
}

}  // namespace

double parseNumber(const std::string& text, const std::string& option, const std::string& whole) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  throw InputError(option + " " + whole + ": '" + text + "' is not a number");
}

std::uint16_t parsePort(const std::string& text, const std::string& option, const std::string& whole) {
  const double value = parseNumber(text, option, whole);
  if (value < 1 || value > 65535 || value != std::floor(value))
    throw InputError(option + " " + whole + ": '" + text + "' is not a UDP port (1..65535)");
  return static_cast<std::uint16_t>(value);
}

HostPort parseHostPort(const std::string& text, const std::string& option) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) throw InputError(option + " " + text + ": expected HOST:PORT");
  return {text.substr(0, colon), parsePort(text.substr(colon + 1), option, text)};
}

SilenceWindow parseLidarSilence(const std::string& text) {
  const auto f = fields(text, 3, "--lidar-silence", "NAME:FROM:TO (seconds)");
  if (f[0].empty()) throw InputError("--lidar-silence " + text + ": the LiDAR name is empty");
  return {f[0], parseNumber(f[1], "--lidar-silence", text), parseNumber(f[2], "--lidar-silence", text)};
}

SilenceWindow parseGnssSilence(const std::string& text) {
  const auto f = fields(text, 2, "--gnss-silence", "FROM:TO (seconds)");
  return {kGnssStreamName, parseNumber(f[0], "--gnss-silence", text), parseNumber(f[1], "--gnss-silence", text)};
}

ClockJump parseClockJump(const std::string& text) {
  const auto f = fields(text, 3, "--clock-jump", "NAME:AT:SECONDS");
  if (f[0].empty()) throw InputError("--clock-jump " + text + ": the LiDAR name is empty");
  return {f[0], parseNumber(f[1], "--clock-jump", text), parseNumber(f[2], "--clock-jump", text)};
}

}  // namespace rivermap::replay
