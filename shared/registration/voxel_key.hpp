#pragma once
// Integer voxel coordinates of a point and their hash; shared by the preprocessing grid and the local map.
#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace rivermap::registration {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

inline VoxelKey voxelOf(const Eigen::Vector3d& p, double inverse_size) {
  return {static_cast<std::int32_t>(std::floor(p.x() * inverse_size)),
          static_cast<std::int32_t>(std::floor(p.y() * inverse_size)),
          static_cast<std::int32_t>(std::floor(p.z() * inverse_size))};
}

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    // Teschner et al. spatial hash: three large primes, xor-combined.
    return static_cast<std::size_t>((static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) * 73856093u) ^
                                    (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) * 19349669u) ^
                                    (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z)) * 83492791u));
  }
};

}  // namespace rivermap::registration
