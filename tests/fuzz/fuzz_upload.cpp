// A scan upload as the server's reader hands it over: any bytes in every field (the strings terminated within
// their bounds, as Cyclone's deserializer guarantees), any int16 points. validateUpload must say what is wrong;
// what it passes must decode.
#include <cstring>
#include <vector>

#include "rivermap/relocalization.h"
#include "shared/dds/scan_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rivermap_msg_ScanUpload upload;
  std::memset(&upload, 0, sizeof upload);
  const std::size_t fixed = offsetof(rivermap_msg_ScanUpload, xyz_q);
  if (size > 0) std::memcpy(&upload, data, std::min(size, fixed));
  upload.boat_id[sizeof upload.boat_id - 1] = '\0';
  upload.frame_id[sizeof upload.frame_id - 1] = '\0';
  std::vector<std::int16_t> xyz;
  if (size > fixed) {
    xyz.resize((size - fixed) / sizeof(std::int16_t));
    if (!xyz.empty()) std::memcpy(xyz.data(), data + fixed, xyz.size() * sizeof(std::int16_t));
  }
  upload.xyz_q._buffer = xyz.data();
  upload.xyz_q._length = upload.xyz_q._maximum = static_cast<std::uint32_t>(xyz.size());
  if (rivermap::dds::validateUpload(upload).empty()) {
    std::vector<Eigen::Vector3d> points;
    rivermap::dds::decodeScan(upload, points);
  }
  return 0;
}
