#include "shared/velodyne/capture_sweep_reader.hpp"

#include <cmath>
#include <string>

#include "shared/core/input_error.hpp"
#include "shared/velodyne/velodyne_clock.hpp"

namespace rivermap::velodyne {

namespace {
/// The index's stamp against the decoded first firing: well under a block (46-55 us), so the end of the sweep
/// before, which ends at the cut in the same packet and so starts at least a block earlier, is never taken.
constexpr double kStampTolerance_s = 30e-6;
}  // namespace

CaptureSweepReader::CaptureSweepReader(const std::filesystem::path& capture, VelodyneModel model,
                                       const VelodyneCalibration& calibration, VelodynePorts ports, DecoderSettings settings)
    : path_(capture), model_(model), calibration_(calibration), ports_(ports), settings_(settings),
      source_(std::make_unique<VelodynePcapSource>(capture, ports)) {}

CaptureSweepReader::~CaptureSweepReader() = default;

void CaptureSweepReader::read(std::uint64_t offset, double stamp_s, io::LidarCloud& cloud) {
  source_->seek(offset);
  VelodyneDecoder decoder(model_, calibration_, settings_);
  VelodyneClock clock(LidarClock::kGnss, stamp_s);  // the index's stamp gives the hour
  VelodynePacket packet;
  completed_.clear();
  const auto take = [&] {
    for (auto& sweep : completed_) {
      // The end of the sweep before (from the packet's first block to the cut) starts earlier. A sweep whose
      // first firing is the packet's first does not show the cut, so the stamp decides, not starts_at_cut.
      if (sweep.stamp_s < stamp_s - kStampTolerance_s) continue;
      if (sweep.stamp_s > stamp_s + kStampTolerance_s)
        throw InputError(path_.string() + ": the sweep at byte " + std::to_string(offset) + " starts at " +
                         std::to_string(sweep.stamp_s) + " s, the index says " + std::to_string(stamp_s) + " s");
      cloud.swap(sweep.cloud);
      return true;
    }
    completed_.clear();
    return false;
  };
  while (source_->next(packet)) {
    if (packet.kind != PacketKind::kData) continue;
    const auto header = parseDataPacket(packet.data, packet.size);
    decoder.addPacket(packet.data, packet.size, clock.stamp_s(header->stamp_us_past_hour, packet.host_stamp_s), completed_);
    if (take()) return;
  }
  decoder.finish(completed_);  // the capture's last sweep ends with the file, not at a cut
  if (take()) return;
  throw InputError(path_.string() + ": no complete sweep from byte " + std::to_string(offset) + " (the capture ends)");
}

}  // namespace rivermap::velodyne
