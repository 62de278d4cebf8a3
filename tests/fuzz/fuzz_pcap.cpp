// pcap and pcapng captures, and every UDP datagram in them through the Velodyne data and position packet
// parsers and a VLP-16 decoder.
#include <vector>

#include "shared/core/input_error.hpp"
#include "shared/velodyne/pcap_reader.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "shared/velodyne/velodyne_decoder.hpp"
#include "shared/velodyne/velodyne_packet.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rivermap::velodyne;
  rivermap::fuzz::MemoryFile file(data, size);
  try {
    PcapReader reader(file.path());
    VelodyneDecoder decoder(VelodyneModel::kVlp16, nominalCalibration(VelodyneModel::kVlp16));
    std::vector<Sweep> sweeps;
    UdpDatagram datagram;
    for (int i = 0; i < 10000 && reader.next(datagram); ++i) {
      (void)parsePositionPacket(datagram.payload, datagram.size);
      decoder.addPacket(datagram.payload, datagram.size, datagram.capture_stamp_s, sweeps);
      sweeps.clear();
    }
    decoder.finish(sweeps);
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
