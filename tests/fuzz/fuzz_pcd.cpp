// PCD files (ascii, binary, binary_compressed) as any tool may have written them.
#include "shared/core/input_error.hpp"
#include "shared/io/lidar_pcd.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rivermap::fuzz::MemoryFile file(data, size);
  try {
    rivermap::io::LidarCloud cloud;
    rivermap::io::readLidarPcd(file.path(), cloud);
  } catch (const rivermap::InputError&) {
  }
  return 0;
}
