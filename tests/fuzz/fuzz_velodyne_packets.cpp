// Raw Velodyne UDP payloads, as a LiDAR (or anything else on its port) sends them: the input is cut into
// datagrams of the sizes the first bytes choose, each through the packet parsers and a decoder of the model the
// first byte chooses.
#include <vector>

#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"
#include "shared/velodyne/velodyne_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rivermap::velodyne;
  if (size < 2) return 0;
  const VelodyneModel models[] = {VelodyneModel::kVlp16, VelodyneModel::kVlp32c, VelodyneModel::kHdl32e};
  const VelodyneModel model = models[data[0] % 3];
  VelodyneDecoder decoder(model, nominalCalibration(model));
  std::vector<Sweep> sweeps;
  double stamp_s = 1.7e9;
  for (std::size_t at = 1; at < size;) {
    // Mostly whole data packets (1206 bytes), sometimes a position packet (512) or a stray size.
    const std::uint8_t pick = data[at++];
    const std::size_t length = std::min<std::size_t>(size - at, pick < 200 ? 1206 : pick < 230 ? 512 : pick);
    (void)parseDataPacket(data + at, length);
    (void)parsePositionPacket(data + at, length);
    decoder.addPacket(data + at, length, stamp_s, sweeps);
    stamp_s += 0.0013;
    sweeps.clear();
    at += length;
  }
  decoder.finish(sweeps);
  return 0;
}
