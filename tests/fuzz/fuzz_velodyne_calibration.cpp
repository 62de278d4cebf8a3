// Velodyne calibrations in the ROS velodyne_pointcloud YAML format, for the model the first byte chooses.
#include "shared/core/input_error.hpp"
#include "shared/velodyne/velodyne_calibration.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rivermap::velodyne;
  if (size < 1) return 0;
  const VelodyneModel models[] = {VelodyneModel::kVlp16, VelodyneModel::kVlp32c, VelodyneModel::kHdl32e};
  rivermap::fuzz::MemoryFile file(data + 1, size - 1);
  try {
    (void)readVelodyneCalibration(file.path(), models[data[0] % 3]);
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
