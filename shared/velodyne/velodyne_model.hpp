#pragma once
// What differs between the Velodyne models we read: laser count, distance unit, firing timing, product id.
// Timing follows the user manuals' timing tables: the packet's timestamp is the first firing of its first block,
// and every return has a fixed offset from it.
//   VLP-16:  two firing sequences of 16 lasers per block; a sequence every 55.296 us, lasers 2.304 us apart.
//   VLP-32C: one sequence of 32 lasers per block (fired in pairs); 55.296 us per block, pairs 2.304 us apart.
//   HDL-32E: one sequence of 32 lasers per block; 46.080 us per block, lasers 1.152 us apart.
// In dual return mode two consecutive blocks hold the two returns of the same firing (even block: last return,
// odd block: strongest, or second strongest when the strongest is the last), so offsets advance per block pair.
#include <cstdint>
#include <optional>
#include <string_view>

namespace rivermap::velodyne {

enum class VelodyneModel { kVlp16, kVlp32c, kHdl32e };

/// "VLP-16", "VLP-32C", "HDL-32E" (the manifest's model names); the same without '-', any case, also parse.
std::optional<VelodyneModel> parseVelodyneModel(std::string_view text);
std::string_view toString(VelodyneModel model);

/// Packet byte 1204: how the sensor reports returns.
enum class ReturnMode : std::uint8_t { kStrongest = 0x37, kLast = 0x38, kDual = 0x39 };
std::optional<ReturnMode> returnModeFromByte(std::uint8_t byte);
std::string_view toString(ReturnMode mode);  ///< "strongest", "last", "dual"

int laserCount(VelodyneModel model);
/// Packet byte 1205 of current firmware (0x22, 0x28, 0x21). Early VLP-16 firmware reports 0x21 too, so the
/// decoder counts a mismatch instead of refusing the packet.
std::uint8_t productId(VelodyneModel model);
/// Distance unit when the calibration does not say: 2 mm, except 4 mm for the VLP-32C (as ROS's calibration).
double defaultDistanceResolution_m(VelodyneModel model);

/// Firing sequences per block (2 for the VLP-16, 1 otherwise) and lasers per sequence.
int sequencesPerBlock(VelodyneModel model);
/// Time from one block's azimuth to the next block's (single return) [s]: two sequences for the VLP-16.
double blockDuration_s(VelodyneModel model);
/// Time of return `channel` (0..31 in the block) of block `block` (0..11) after the packet's stamp [s].
double firingOffset_s(VelodyneModel model, bool dual, int block, int channel);
/// Data packets per second the sensor sends (independent of the rotation rate): 12 blocks of firings per packet.
double packetRate_hz(VelodyneModel model, bool dual);

}  // namespace rivermap::velodyne
