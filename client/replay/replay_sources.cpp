#include "client/replay/replay_sources.hpp"

#include <algorithm>

#include "client/replay/replay_options.hpp"
#include "shared/core/input_error.hpp"
#include "shared/dataset/pass_dataset.hpp"

namespace rivermap::replay {
namespace {

constexpr int kPositionPortOffset = 8308 - 2368;  // the Velodyne defaults, also 2370 -> 8310

std::vector<CaptureSeekPoint> seekIndex(const dataset::PassDataset& pass, const dataset::LidarEntry& lidar) {
  std::vector<CaptureSeekPoint> index;
  const std::string where = (pass.resolve(lidar.frames_dir) / "frames.csv").string();
  for (const auto& frame : pass.frames(lidar.name))
    index.push_back({frame.stamp_s, dataset::captureOffset(frame, where)});
  return index;
}

LidarSource captureSource(const dataset::PassDataset& pass, const dataset::LidarEntry& lidar) {
  if (lidar.capture.empty())
    throw InputError(
        pass.folder().string() + ": LiDAR '" + lidar.name + "' (manifest lidars[].capture) is kept as PCD " +
        "sweeps, not as a capture, and rivermap-replay plays captures (rivermap-sim --lidar-format capture " +
        "writes them); --skip-lidar " + lidar.name + " leaves it out");
  LidarSource source{lidar.name, {}};
  const auto data = static_cast<std::uint16_t>(lidar.data_port);
  const auto position = static_cast<std::uint16_t>(lidar.position_port);
  source.capture.file = pass.resolve(lidar.capture);
  source.capture.file_ports = {data, position};
  source.capture.send_ports = {data, position};
  source.capture.index = seekIndex(pass, lidar);
  return source;
}

}  // namespace

PassSources passSources(const std::filesystem::path& folder, const std::vector<std::string>& skip_lidars) {
  if (!std::filesystem::is_directory(folder)) throw InputError(folder.string() + ": no pass folder there");
  const dataset::PassDataset pass = dataset::PassDataset::open(folder);
  const auto& lidars = pass.manifest().lidars;
  for (const auto& skip : skip_lidars)
    if (std::none_of(lidars.begin(), lidars.end(), [&](const auto& lidar) { return lidar.name == skip; }))
      throw InputError("--skip-lidar " + skip + ": the pass " + folder.string() + " has no LiDAR of that name");
  PassSources sources;
  for (const auto& lidar : lidars)
    if (std::find(skip_lidars.begin(), skip_lidars.end(), lidar.name) == skip_lidars.end())
      sources.lidars.push_back(captureSource(pass, lidar));
  sources.nmea_log = pass.resolve(pass.manifest().gnss.log);
  return sources;
}

LidarSource parseLidarFileSpec(const std::string& text) {
  const std::string option = "--lidar";
  const auto equals = text.find('=');
  const auto colon = text.find(':', equals == std::string::npos ? 0 : equals);
  if (equals == std::string::npos || equals == 0 || colon == std::string::npos)
    throw InputError(option + " " + text + ": expected NAME=FILE.pcap:DATA_PORT[:POSITION_PORT]");
  std::string rest = text.substr(colon + 1);
  const auto second = rest.find(':');
  LidarSource source{text.substr(0, equals), {}};
  source.capture.file = text.substr(equals + 1, colon - equals - 1);
  const std::uint16_t data = parsePort(rest.substr(0, second), option, text);
  if (second == std::string::npos && data + kPositionPortOffset > 65535)
    throw InputError(option + " " + text + ": give the POSITION_PORT (DATA_PORT + 5940 is no UDP port)");
  const std::uint16_t position = second == std::string::npos ? static_cast<std::uint16_t>(data + kPositionPortOffset)
                                                             : parsePort(rest.substr(second + 1), option, text);
  source.capture.send_ports = {data, position};
  if (!std::filesystem::is_regular_file(source.capture.file))
    throw InputError(option + " " + text + ": no capture file " + source.capture.file.string());
  return source;
}

void offsetPorts(std::vector<LidarSource>& lidars, int offset) {
  for (auto& lidar : lidars) {
    auto& ports = lidar.capture.send_ports;
    for (std::uint16_t* port : {&ports.data, &ports.position}) {
      const int moved = *port + offset;
      if (moved < 1 || moved > 65535)
        throw InputError("--port-offset " + std::to_string(offset) + ": " + lidar.name + "'s port " +
                         std::to_string(*port) + " would become " + std::to_string(moved) + ", not a UDP port");
      *port = static_cast<std::uint16_t>(moved);
    }
  }
}

}  // namespace rivermap::replay
