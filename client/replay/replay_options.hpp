#pragma once
// Parsing of the option values of rivermap-replay that carry more than one number; each throws InputError
// naming the option and the text.
#include <cstdint>
#include <string>

#include "client/replay/fault_settings.hpp"

namespace rivermap::replay {

struct HostPort {
  std::string host;
  std::uint16_t port = 0;
};

/// "HOST:PORT", port 1..65535.
HostPort parseHostPort(const std::string& text, const std::string& option);
/// "NAME:FROM:TO" [playback s] (--lidar-silence).
SilenceWindow parseLidarSilence(const std::string& text);
/// "FROM:TO" [playback s] (--gnss-silence).
SilenceWindow parseGnssSilence(const std::string& text);
/// "NAME:AT:SECONDS" [playback s, s] (--clock-jump).
ClockJump parseClockJump(const std::string& text);

/// A number, the whole of `text`; throws InputError "<option> <whole>: '<text>' is not a number".
double parseNumber(const std::string& text, const std::string& option, const std::string& whole);
/// A UDP port 1..65535.
std::uint16_t parsePort(const std::string& text, const std::string& option, const std::string& whole);

}  // namespace rivermap::replay
