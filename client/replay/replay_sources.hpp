#pragma once
// What a replay reads: the LiDAR captures and the GNSS log of a pass folder (docs/dataset-format.md, manifest
// `capture` objects), or capture files named on the command line.
#include <filesystem>
#include <string>
#include <vector>

#include "client/replay/capture_stream.hpp"

namespace rivermap::replay {

struct LidarSource {
  std::string name;
  CaptureStreamSettings capture;  ///< the file, its ports, where to send, and the frame index for --from
};

struct PassSources {
  std::vector<LidarSource> lidars;
  std::filesystem::path nmea_log;
};

/// The captures (sent to their manifest ports) and the NMEA log of a pass. Throws InputError naming the folder,
/// file or field: no pass there, a LiDAR kept as PCD sweeps (unless in `skip_lidars`), a name in `skip_lidars`
/// that the pass does not have.
PassSources passSources(const std::filesystem::path& folder, const std::vector<std::string>& skip_lidars);

/// "NAME=FILE:DATA_PORT[:POSITION_PORT]": every 1206-byte datagram of the capture FILE (any port) is the LiDAR's
/// data, every 512-byte one its position packets, sent to DATA_PORT and POSITION_PORT (default DATA_PORT + 5940,
/// so 2368 -> 8308 and 2370 -> 8310, the Velodyne defaults). Throws InputError naming the option.
LidarSource parseLidarFileSpec(const std::string& text);

/// Adds `offset` to every LiDAR's send ports (several boats on one machine); throws InputError when a port
/// leaves 1..65535.
void offsetPorts(std::vector<LidarSource>& lidars, int offset);

}  // namespace rivermap::replay
