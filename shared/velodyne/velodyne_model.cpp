#include "shared/velodyne/velodyne_model.hpp"

#include <algorithm>
#include <cctype>
#include <string>

namespace rivermap::velodyne {
namespace {

constexpr double kVlpSequence_s = 55.296e-6;
constexpr double kVlpLaserStep_s = 2.304e-6;
constexpr double kHdl32Sequence_s = 46.080e-6;
constexpr double kHdl32LaserStep_s = 1.152e-6;
constexpr int kBlocksPerPacket = 12;

std::string normalised(std::string_view text) {
  std::string out;
  for (char c : text)
    if (c != '-' && c != '_') out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::optional<VelodyneModel> parseVelodyneModel(std::string_view text) {
  const std::string name = normalised(text);
  if (name == "VLP16") return VelodyneModel::kVlp16;
  if (name == "VLP32C") return VelodyneModel::kVlp32c;
  if (name == "HDL32E") return VelodyneModel::kHdl32e;
  return std::nullopt;
}

std::string_view toString(VelodyneModel model) {
  switch (model) {
    case VelodyneModel::kVlp16: return "VLP-16";
    case VelodyneModel::kVlp32c: return "VLP-32C";
    case VelodyneModel::kHdl32e: return "HDL-32E";
  }
  return "VLP-16";
}

std::optional<ReturnMode> returnModeFromByte(std::uint8_t byte) {
  switch (byte) {
    case 0x37: return ReturnMode::kStrongest;
    case 0x38: return ReturnMode::kLast;
    case 0x39: return ReturnMode::kDual;
    default: return std::nullopt;
  }
}

std::string_view toString(ReturnMode mode) {
  switch (mode) {
    case ReturnMode::kStrongest: return "strongest";
    case ReturnMode::kLast: return "last";
    case ReturnMode::kDual: return "dual";
  }
  return "strongest";
}

int laserCount(VelodyneModel model) { return model == VelodyneModel::kVlp16 ? 16 : 32; }

std::uint8_t productId(VelodyneModel model) {
  switch (model) {
    case VelodyneModel::kVlp16: return 0x22;
    case VelodyneModel::kVlp32c: return 0x28;
    case VelodyneModel::kHdl32e: return 0x21;
  }
  return 0;
}

double defaultDistanceResolution_m(VelodyneModel model) { return model == VelodyneModel::kVlp32c ? 0.004 : 0.002; }

int sequencesPerBlock(VelodyneModel model) { return model == VelodyneModel::kVlp16 ? 2 : 1; }

double blockDuration_s(VelodyneModel model) {
  switch (model) {
    case VelodyneModel::kVlp16: return 2 * kVlpSequence_s;
    case VelodyneModel::kVlp32c: return kVlpSequence_s;
    case VelodyneModel::kHdl32e: return kHdl32Sequence_s;
  }
  return kVlpSequence_s;
}

double firingOffset_s(VelodyneModel model, bool dual, int block, int channel) {
  const int firing_block = dual ? block / 2 : block;  // both returns of a firing share its time
  switch (model) {
    case VelodyneModel::kVlp16:
      return kVlpSequence_s * (2 * firing_block + channel / 16) + kVlpLaserStep_s * (channel % 16);
    case VelodyneModel::kVlp32c:
      return kVlpSequence_s * firing_block + kVlpLaserStep_s * (channel / 2);
    case VelodyneModel::kHdl32e:
      return kHdl32Sequence_s * firing_block + kHdl32LaserStep_s * channel;
  }
  return 0.0;
}

double packetRate_hz(VelodyneModel model, bool dual) {
  const double firings_per_packet = dual ? kBlocksPerPacket / 2.0 : kBlocksPerPacket;
  return 1.0 / (firings_per_packet * blockDuration_s(model));
}

}  // namespace rivermap::velodyne
